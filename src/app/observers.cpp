#include "app/observers.hpp"

#include <algorithm>
#include <cmath>

#include "measure/health.hpp"

namespace chute {

namespace {
std::int64_t steps_for(double time_units, double dt) {
  return std::max<std::int64_t>(1, std::llround(time_units / dt));
}
}  // namespace

std::vector<std::unique_ptr<Observer>> make_observers(const Scene& scene, const ChuteConfig& cfg,
                                                      const std::string& run_dir) {
  std::vector<std::unique_ptr<Observer>> obs;
  (void)run_dir;
  const double dt = cfg.model.dt;

  // Health checks and the energy balance: always on (a record step every interval).
  HealthConfig hc;
  hc.interval = steps_for(scene.num("health.interval"), dt);
  hc.max_overlap = scene.num("health.max_overlap");
  hc.overlap_rule = scene.num("health.overlap_rule");
  hc.below_base = scene.num("health.below_base");
  hc.max_height = scene.num("health.max_height");
  obs.push_back(std::make_unique<HealthObserver>(hc));
  return obs;
}

}  // namespace chute
