#pragma once
// The benchmark's workloads: what is simulated, and how each initial (flowing) state is made
// once with ChuteLab's own tools and cached as a LAMMPS data file that every code starts from.
#include <cstdint>
#include <string>
#include <vector>

#include "run/configure.hpp"

namespace chute {

// One preparation stage: stiffness k_n × k_factor (damping and dt scaled so every contact keeps
// its restitution and its steps per contact), for `duration` time units at the workload's θ.
struct PrepStage {
  double k_factor;
  double duration;
};

struct BenchWorkload {
  std::string name;   // key in bench.json
  std::string title;  // one line for the table
  std::string scene;  // TOML of the timed run: box, grains, contact law, dt (no initial_state)
  double theta_deg = 0;
  std::size_t total_grains = 0;   // 0: flowing count from box.h; else base + flowing = this
  std::string start_from;         // "": base + lattice fill; else that workload's state
  std::vector<PrepStage> prep;
  std::int64_t steps = 0, quick_steps = 0;  // timed steps per run
  std::int64_t ke_every = 100;              // KE trace interval (the physics check)
};

std::vector<BenchWorkload> bench_workloads();

// The workload's scene; starting from initial_state when given.
Scene bench_scene(const BenchWorkload& w, const std::string& initial_state);

// Everything a peer needs to set up the same contact law (from the scene, as ChuteLab reads it).
struct BenchPhysics {
  double k_n, k_t, gamma_n, gamma_t, mu, dt, theta_deg, skin;
  std::size_t grains = 0, frozen = 0;
};
BenchPhysics bench_physics(const BenchWorkload& w, const std::string& data_file);

// The data file holding the workload's initial state; prepared (minutes, once) when missing.
std::string prepare_workload_state(const BenchWorkload& w, const std::vector<BenchWorkload>& all,
                                   const std::string& cache_dir, int threads, const LogFn& log);

}  // namespace chute
