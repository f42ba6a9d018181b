// The live mode's frame renderer: render/'s off-screen grain pictures, one renderer per
// colouring (each keeps its camera, so the live picture does not jump). Without OpenGL the
// live mode still runs; frames then carry no image (live.json and live.html are still written).
#include <cstdio>
#include <map>
#include <memory>

#include "classroom/live_session.hpp"
#include "grain_dataset.hpp"
#include "grain_renderer.hpp"
#include "image.hpp"

namespace chute {

FrameRenderer live_frame_renderer() {
  struct Renderers {
    std::map<std::string, std::unique_ptr<GrainRenderer>> by_color;
  };
  auto rs = std::make_shared<Renderers>();
  try {
    RenderOptions o;
    o.width = 1280;
    o.height = 960;
    rs->by_color["sliding"] = std::make_unique<GrainRenderer>(o);  // fails here if there is no OpenGL
  } catch (const std::exception& e) {
    std::fprintf(stderr, "live: no pictures (%s)\n", e.what());
    return {};
  }
  return [rs](const Snapshot& s, const std::string& color, const std::string& png) {
    auto& r = rs->by_color[color];
    if (!r) {
      RenderOptions o;
      o.width = 1280;
      o.height = 960;
      o.color = parse_color_by(color);
      r = std::make_unique<GrainRenderer>(o);
    }
    write_png(r->render(grains_dataset(s, 0.0)), png);  // H unknown here: left out of the title
  };
}

}  // namespace chute
