#pragma once
// The benchmark as `chutelab bench` runs it (docs/performance.md): the workloads, the codes,
// the thread counts and repeats, the kinetic-energy check against the peers, bench.json.
#include <cstdint>
#include <string>
#include <vector>

namespace chute {

struct BenchArgs {
  bool quick = false;
  std::string out = "bench.json";
  std::string cache_dir, work_dir;
  std::vector<std::string> codes = {"chutelab", "lammps", "liggghts"};
  std::vector<std::string> workloads;
  std::vector<int> threads = {1, 2};
  int repeats = 0;  // 0: 5 (1 with --quick)
  // Every timed run lasts at least this long (its steps set from a short pilot run of the same
  // code and thread count); not with --quick, whose figures are a smoke check only.
  double min_seconds = 10.0;
  double steps_scale = 1.0;
  double peer_skin = 0.0;  // 0: the same skin as ChuteLab's scene
  bool codes_given = false;  // --codes named: a missing peer is an error (exit 2), not skipped
  bool observers = true;
  int output_frames = 10;  // VTU / PNG frames over an output-cost run
  double timeout_s = 600;
  // On a shared machine a waiting thread (or MPI rank) must not spin while its partner waits
  // for a core; these were the fastest settings for each code there (docs/performance.md).
  std::string omp_wait_policy = "passive";
  std::string mpi_args = "--bind-to none --mca mpi_yield_when_idle 1";
  std::int64_t ke_check_steps = 1000;  // chaos amplifies round-off beyond this
};

// Returns the exit code (0 done, 1 a result file that could not be written, 2 bad input).
int run_bench(const BenchArgs& a);

}  // namespace chute
