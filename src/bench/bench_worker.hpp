#pragma once
// ChuteLab's timed side of the benchmark (the hidden `chutelab bench-worker` subcommand).
#include <cstdint>
#include <string>

namespace chute {

struct WorkerArgs {
  std::string scene;          // scene file with initial_state set
  std::int64_t steps = 1000;  // timed steps
  std::int64_t ke_every = 100;
  int threads = 1;
  std::string json;           // result file
  bool observers = false;     // also run the scene's observers (their cost is measured)
  int vtu_frames = 0;         // > 0: also write this many VTU frames over the run
  int png_frames = 0;         // > 0: also render this many PNG pictures over the run
};

int bench_worker(const WorkerArgs& a);

}  // namespace chute
