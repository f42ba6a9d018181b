// The live mode's frame renderer: render/'s off-screen grain pictures, one renderer per
// colouring (each keeps its camera, so the live picture does not jump), encoded as PNG bytes.
// Without OpenGL the live mode still runs; frames then carry no image (live.json and the
// page's numbers and charts still update).
#include <cstdio>
#include <map>
#include <memory>

#include "classroom/live_setup.hpp"
#include "grain_dataset.hpp"
#include "grain_renderer.hpp"
#include "image.hpp"

namespace chute {

FrameRenderer live_frame_renderer(int width, int height) {
  struct Renderers {
    std::map<std::string, std::unique_ptr<GrainRenderer>> by_color;
    std::map<std::string, double> theta;  // slope each camera was tilted for
  };
  auto rs = std::make_shared<Renderers>();
  const auto options = [width, height](const std::string& color) {
    RenderOptions o;
    o.width = width;
    o.height = height;
    o.color = parse_color_by(color);
    return o;
  };
  try {
    rs->by_color["sliding"] = std::make_unique<GrainRenderer>(options("sliding"));  // fails here without OpenGL
  } catch (const std::exception& e) {
    std::fprintf(stderr, "live: no pictures (%s)\n", e.what());
    return {};
  }
  return [rs, options](const Snapshot& s, const std::string& color) {
    auto& r = rs->by_color[color];
    if (!r) r = std::make_unique<GrainRenderer>(options(color));
    // A new slope tilts the view again (the picture keeps the lab's vertical up).
    auto seen = rs->theta.find(color);
    if (seen != rs->theta.end() && seen->second != s.theta_deg) r->reset_camera();
    rs->theta[color] = s.theta_deg;
    return encode_png(r->render(grains_dataset(s, 0.0)));  // H unknown here: left out of the title
  };
}

}  // namespace chute
