#include "app/observers.hpp"

namespace chute {

std::vector<std::unique_ptr<Observer>> make_observers(const Scene& scene, const ChuteConfig& cfg,
                                                      const std::string& run_dir) {
  std::vector<std::unique_ptr<Observer>> obs;
  (void)scene;
  (void)cfg;
  (void)run_dir;
  return obs;
}

}  // namespace chute
