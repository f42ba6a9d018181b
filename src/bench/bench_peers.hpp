#pragma once
// Running the benchmark's codes as child processes: LAMMPS and LIGGGHTS from the input templates
// in bench/, and ChuteLab's own timed worker. Finds the peers (never installs them).
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bench/bench_workloads.hpp"

namespace chute {

struct ProcResult {
  int exit_code = -1;     // -1: did not start or was killed
  bool timed_out = false;
  long max_rss_kb = 0;    // peak resident set of the child (largest process of its tree)
  double wall_s = 0;
};

// Runs argv with stdout and stderr into log_path, in its own process group (killed whole on
// timeout). extra_env: "NAME=value" entries added to the environment.
ProcResult run_process(const std::vector<std::string>& argv, const std::string& log_path, double timeout_s,
                       const std::vector<std::string>& extra_env = {});

// Output of a shell command (for versions); "" on failure.
std::string command_output(const std::string& cmd);

struct Peer {
  std::string code;     // "lammps" or "liggghts"
  std::string binary;   // absolute path, "" when unavailable
  std::string package;  // Debian package
  std::string version;  // from the package manager
  std::string note;     // why it is unavailable
  bool available() const { return !binary.empty(); }
};

// Looks the peer up on PATH. A missing one is never installed: its note names the Debian
// package and the apt-get command.
Peer find_peer(const std::string& code);

struct TimedRun {
  bool ok = false;
  std::string error;
  double wall_s = 0;           // the timed loop only (LAMMPS: "Loop time")
  double cpu_s = 0;            // CPU time of that loop, all threads/processes (0: not reported)
  std::int64_t steps = 0, grains = 0;
  std::vector<std::pair<std::int64_t, double>> ke;  // (step, translational kinetic energy)
  long peak_rss_kb = 0;
  double engine_bytes = 0;     // ChuteLab only: Engine::memory_bytes()
  double rss_growth_kb = 0;    // ChuteLab only: resident memory added by the engine
  std::int64_t frames = 0;     // ChuteLab only: VTU or PNG frames written (output-cost runs)
  double handover_ns = NAN;    // runs on several cores: the core hand-over probed just before (NaN: none)
  std::string log_file;
};

// Runs LAMMPS or LIGGGHTS (procs MPI processes; 1 = no mpirun) on the data file.
TimedRun run_peer(const Peer& p, const std::string& input_file, const BenchPhysics& phys,
                  const std::string& data_file, std::int64_t steps, std::int64_t thermo, int procs,
                  const std::string& work_dir, const std::string& tag, double timeout_s,
                  const std::string& mpi_args = "");

// What ChuteLab's worker runs besides the steps: nothing, the scene's observers (profile
// sampling etc. at their default intervals), or those plus VTU files or PNG pictures.
enum class BenchOutput { None, Observers, Vtu, Png };

// Runs ChuteLab's worker (`chutelab bench-worker`) on a scene file. `frames`: the number of VTU
// or PNG frames over the run (output-cost runs only).
TimedRun run_chutelab(const std::string& scene_file, std::int64_t steps, std::int64_t ke_every, int threads,
                      BenchOutput output, const std::string& work_dir, const std::string& tag, double timeout_s,
                      const std::string& omp_wait_policy = "", int frames = 4);

}  // namespace chute
