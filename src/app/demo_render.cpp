// The demo's pictures. Until the off-screen renderer (render/) is linked into the app, the
// demo makes its numbers, table and summary only, and says so.
#include "app/demo_render.hpp"

namespace chute {

std::vector<std::string> demo_render_sets(const DemoSpec&, double) { return {}; }

DemoRenderResult render_demo(const DemoSpec&, const std::string&, const std::vector<DemoPoint>&) {
  DemoRenderResult r;
  r.note = "pictures, movie and plot not made: this build has no off-screen renderer (render/)";
  return r;
}

}  // namespace chute
