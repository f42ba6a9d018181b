#pragma once
// One Run of a scene with the demo sampler attached beside the scene's own observers: the
// measuring tool of the demo's fidelity search (`chutelab demo-probe`). Writes DIR/scene.toml,
// DIR/summary.json (every entry of `chutelab run`'s summary, the sampler's under "demo_sampler",
// and the run's CPU time on its thread, which a shared machine does not inflate the way it
// inflates wall time) and DIR/series.csv (the sampler's time series). Stages run their full
// durations (no stage judge); no checkpoints, no final state.
#include <string>

#include <nlohmann/json.hpp>

#include "classroom/demo_sampler.hpp"
#include "run/run.hpp"

namespace chute {

struct ProbeOptions {
  double sample_interval = 0.5;  // sqrt(d/g) between samples
  int blocks = 8;                // blocks of the standard errors
  bool live_series = false;      // append each sample to DIR/series.live.csv while running
};

// Same exit codes as run_scene(). The summary is returned through summary_out when given.
int probe_scene(const RunArgs& a, const ProbeOptions& o, nlohmann::json* summary_out = nullptr);

// CPU seconds used so far by the calling thread (the engine runs on it at one thread).
double thread_cpu_seconds();

}  // namespace chute
