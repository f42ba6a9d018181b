#pragma once
// Everything `run` checks before it makes anything, and nothing else: `chutelab check` prints
// this plan, `run` starts from it. A plan that is made has passed every validation the run
// would do (scene keys, time step, sizes, contradictions between keys, initial_state read and
// compared with the scene, the run folder), so a run that gets past it fails only for reasons
// no check can see beforehand (a full disk later on, a health stop).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "chute/chute_config.hpp"
#include "io/scene.hpp"
#include "run/configure.hpp"
#include "run/run.hpp"

namespace chute {

struct RunPlan {
  Scene scene;
  ChuteConfig cfg;
  std::string dir;                      // the run folder
  int threads = 1;
  std::unique_ptr<InitialState> init;   // read from initial_state (nullptr: poured or cached base)
  std::size_t n_flowing = 0;            // the grains the run will have
  std::size_t n_base = 0;               // exact when known (a state, a cached base), else estimated
  bool n_base_estimated = false;
  std::string base_note;                // where the base comes from
  std::uint64_t output_bytes = 0;       // largest output (final state and checkpoints)
  std::vector<std::string> warnings;    // legal but probably not meant
};

// Throws SceneError / RunFolderError (bad input, exit code 2) at the first problem.
RunPlan plan_run(const RunArgs& a, const RunOptions& o);

// Contradictions between keys that every key's own range allows (bulk_lo above bulk_hi, no
// flowing grains, profiles cut below the flow's top, measuring asked for but never done).
void check_semantics(const Scene& s, const ChuteConfig& c, bool has_initial_state, std::vector<std::string>* warnings);

// Output a run writes at most: final state, keep + 1 checkpoints (one being written).
std::uint64_t output_estimate(const Scene& s, const ChuteConfig& c);

// `chutelab check`: the plan, printed. Returns the exit code.
int check_run(const RunArgs& a);

}  // namespace chute
