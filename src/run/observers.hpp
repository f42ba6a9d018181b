#pragma once
// The observers a scene asks for, built from its keys. One place to plug a new output in.
#include <memory>
#include <string>
#include <vector>

#include "run/runner.hpp"
#include "chute/chute_config.hpp"
#include "io/scene.hpp"
#include "measure/observer.hpp"

namespace chute {

std::vector<std::unique_ptr<Observer>> make_observers(const Scene& scene, const ChuteConfig& cfg,
                                                      const std::string& run_dir);

// Stage end conditions ("arrested", "steady" from the time series' regime classifier,
// "converged" from the profiles' errors), judged every check_interval time units.
struct JudgeSpec {
  StageJudge judge;
  double check_interval = 1.0;
};
JudgeSpec make_stage_judge(const std::vector<std::unique_ptr<Observer>>& observers, const Scene& scene);

// profiles.converge_tol > 0 makes every measuring stage end once converged; a stage asking for
// "converged" without a tolerance is a scene error.
void apply_convergence_ends(const Scene& scene, std::vector<Stage>& stages);

}  // namespace chute
