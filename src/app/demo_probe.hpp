#pragma once
// One run of a scene with the demo sampler attached: the measuring tool of the demo's
// fidelity search (`chutelab demo-probe`) and the demo's runner until the profile module
// writes `averages` into summary.json. Writes DIR/scene.toml, DIR/summary.json (the run
// command's main entries plus the sampler's averages, errors and drifts, wall and CPU time)
// and DIR/series.csv (the time series over the whole run).
#include <string>

#include <nlohmann/json.hpp>

#include "app/demo_sampler.hpp"
#include "app/run_command.hpp"

namespace chute {

struct ProbeOptions {
  double sample_interval = 0.5;  // sqrt(d/g) between samples
  double bin_width = 0.5;        // d, depth bins of the local temperature
  int blocks = 8;                // blocks of the standard errors
  bool live_series = false;      // append each sample to DIR/series.live.csv while running
};

// Same exit codes as run_scene(). The summary is returned through summary_out when given.
int probe_scene(const RunArgs& a, const ProbeOptions& o, nlohmann::json* summary_out = nullptr);

// CPU seconds used so far by the calling thread (the engine runs on it at one thread).
double thread_cpu_seconds();

}  // namespace chute
