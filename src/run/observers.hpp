#pragma once
// The observers a scene asks for, built from its keys. One place to plug a new output in.
#include <memory>
#include <string>
#include <vector>

#include "run/runner.hpp"
#include "chute/chute_config.hpp"
#include "io/scene.hpp"
#include "measure/observer.hpp"
#include "measure/profile_observer.hpp"

namespace chute {

// The profile module's settings from the scene's profiles.* keys (sampled every `interval` steps),
// and the regime judge's from regime.*: also what live mode's depth averages use.
ProfileOptions profile_options(const Scene& s, const ChuteConfig& cfg, std::int64_t interval);
RegimeParams regime_params(const Scene& s);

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
