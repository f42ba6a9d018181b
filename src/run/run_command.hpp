#pragma once
// `chutelab run`: scene → run folder. Also the entry point that sweeps, the demo and the
// trade-off study call for each of their runs.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace chute {

struct RunArgs {
  std::string scene;                 // path to the scene file
  std::vector<std::string> sets;     // --set key=value
  std::string out;                   // run folder ("" = runs/<scene name>); with resume: the one to continue
  int threads = 0;                   // 0 = all cores
  bool force = false;                // overwrite an existing run folder
  bool quiet = false;                // no progress output
  bool resume = false;               // continue the run folder `out` from its newest checkpoint
};

// Returns the process exit code (0 ok, 1 failure, 2 bad input, 3 interrupted, 4 a health
// check stopped the run: failed_state.h5 and summary.json say where and why).
int run_scene(const RunArgs& a, nlohmann::json* summary_out = nullptr);
// Validates a scene without running it; prints what would run. Returns the exit code.
int check_scene(const std::string& path, const std::vector<std::string>& sets);

int resolve_threads(int requested);

}  // namespace chute
