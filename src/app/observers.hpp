#pragma once
// The observers a scene asks for, built from its keys. One place to plug a new output in.
#include <memory>
#include <string>
#include <vector>

#include "chute/chute_config.hpp"
#include "io/scene.hpp"
#include "measure/observer.hpp"

namespace chute {

std::vector<std::unique_ptr<Observer>> make_observers(const Scene& scene, const ChuteConfig& cfg,
                                                      const std::string& run_dir);

}  // namespace chute
