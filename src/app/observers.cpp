#include "app/observers.hpp"

#include <algorithm>
#include <cmath>

#include "output_observers.hpp"

namespace chute {

namespace {
// Simulated time -> whole steps (at least one).
std::int64_t steps_for(double interval, double dt) {
  return std::max<std::int64_t>(1, std::llround(interval / dt));
}
}  // namespace

std::vector<std::unique_ptr<Observer>> make_observers(const Scene& scene, const ChuteConfig& cfg,
                                                      const std::string& run_dir) {
  std::vector<std::unique_ptr<Observer>> obs;
  // ---- ParaView files and pictures (render/) ----
  if (scene.num("output.vtk_interval") > 0 && (scene.boolean("output.vtk_grains") || scene.boolean("output.vtk_contacts"))) {
    VtkOutputOptions o;
    o.interval = steps_for(scene.num("output.vtk_interval"), cfg.model.dt);
    o.grains = scene.boolean("output.vtk_grains");
    o.contacts = scene.boolean("output.vtk_contacts");
    o.compressor = parse_compressor(scene.str("output.vtk_compressor"));
    o.h_nominal = cfg.h_nominal;
    obs.push_back(std::make_unique<VtkOutputObserver>(run_dir, o));
  }
  if (scene.num("output.snapshot_interval") > 0) {
    SnapshotOptions o;
    o.interval = steps_for(scene.num("output.snapshot_interval"), cfg.model.dt);
    o.render.color = parse_color_by(scene.str("output.snapshot_color"));
    o.render.width = int(scene.integer("output.snapshot_width"));
    o.render.height = int(scene.integer("output.snapshot_height"));
    o.h_nominal = cfg.h_nominal;
    obs.push_back(std::make_unique<SnapshotObserver>(run_dir, o));  // fails here, before the run, without OpenGL
  }
  return obs;
}

}  // namespace chute
