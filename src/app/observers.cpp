#include "app/observers.hpp"

#include <algorithm>
#include <cmath>

#include "measure/health.hpp"
#include "output_observers.hpp"

namespace chute {

namespace {
std::int64_t steps_for(double time_units, double dt) {
  return std::max<std::int64_t>(1, std::llround(time_units / dt));
}
}  // namespace

std::vector<std::unique_ptr<Observer>> make_observers(const Scene& scene, const ChuteConfig& cfg,
                                                      const std::string& run_dir) {
  std::vector<std::unique_ptr<Observer>> obs;
  const double dt = cfg.model.dt;

  // Health checks and the energy balance: always on (a record step every interval).
  HealthConfig hc;
  hc.interval = steps_for(scene.num("health.interval"), dt);
  hc.max_overlap = scene.num("health.max_overlap");
  hc.overlap_rule = scene.num("health.overlap_rule");
  hc.below_base = scene.num("health.below_base");
  hc.max_height = scene.num("health.max_height");
  obs.push_back(std::make_unique<HealthObserver>(hc));

  // ---- ParaView files and pictures (render/) ----
  if (scene.num("output.vtk_interval") > 0 && (scene.boolean("output.vtk_grains") || scene.boolean("output.vtk_contacts"))) {
    VtkOutputOptions o;
    o.interval = steps_for(scene.num("output.vtk_interval"), dt);
    o.grains = scene.boolean("output.vtk_grains");
    o.contacts = scene.boolean("output.vtk_contacts");
    o.compressor = parse_compressor(scene.str("output.vtk_compressor"));
    o.h_nominal = cfg.h_nominal;
    obs.push_back(std::make_unique<VtkOutputObserver>(run_dir, o));
  }
  if (scene.num("output.snapshot_interval") > 0) {
    SnapshotOptions o;
    o.interval = steps_for(scene.num("output.snapshot_interval"), dt);
    o.render.color = parse_color_by(scene.str("output.snapshot_color"));
    o.render.width = int(scene.integer("output.snapshot_width"));
    o.render.height = int(scene.integer("output.snapshot_height"));
    o.h_nominal = cfg.h_nominal;
    obs.push_back(std::make_unique<SnapshotObserver>(run_dir, o));  // fails here, before the run, without OpenGL
  }
  return obs;
}

}  // namespace chute
