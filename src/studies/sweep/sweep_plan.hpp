#pragma once
// Before anything runs: every point's scene validated, what each point needs (skip: finished
// before; resume: continue its checkpoint; run: from scratch; invalid: never runs), and what it
// will cost (grains × steps / measured rate).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/sweep/sweep_spec.hpp"

namespace chute {

enum class PointAction { Skip, Resume, Run, Invalid };
const char* to_string(PointAction a);

// What the table shows of a point's scene (known before it runs).
struct PointParams {
  double h = 0, theta_deg = 0, mu = 0, k_n = 0, e_n = 0, n_c = 0, dt = 0, lx = 0, ly = 0;
  double t_total = 0, t_measure = 0, base_depth = 0;
  std::int64_t seed = 0;
  std::size_t n_flowing = 0;
};

struct PointPlan {
  PointAction action = PointAction::Run;
  std::string error;       // why a point is invalid
  std::string note;        // why it is rerun ("scene changed", "unfinished", ...)
  std::string resolved;    // the point's resolved scene text
  PointParams params;
  double est_particle_steps = 0, est_wall_s = 0;  // at the full protocol durations
};

// The cost model of the dry run, measured on the development machine (docs/sweeps.md).
struct CostModel {
  // Rates of the engine as `chutelab bench` measured it (docs/performance.md, run E: H = 20,
  // 24°, one thread, particle-steps per CPU second, 33.4 M at k0/100 and 52.3 M at k0).
  double rate = 33.4e6;          // particle-steps per second of one thread at k_ref (dense flow)
  double k_ref = 5.6e4;          // mg/d
  double rate_exponent = 0.098;  // rate ∝ (k_n / k_ref)^exponent: stiffer grains, fewer contacts
  double base_per_area_depth = 1.31;  // base grains per d² of base per d of base.depth
};

// One point's plan: its scene validated, skip / resume / run from what its folder holds.
PointPlan plan_point(const SweepSpec& s, std::size_t i, const std::string& out_dir, bool force, int threads_per_run,
                     const CostModel& cost = {});
// force: rerun every point from scratch (finished ones too).
std::vector<PointPlan> plan_sweep(const SweepSpec& s, const std::string& out_dir, bool force, int threads_per_run,
                                  const CostModel& cost = {});

// A run folder whose summary.json says the run ended normally (not interrupted, no error).
bool summary_complete(const std::string& run_dir, nlohmann::json* summary = nullptr);
// RESUME HOOK: the newest checkpoint of a run folder, "" when it has none
// (the layout of `chutelab run`: RUN_DIR/checkpoints/ckpt-<step>.h5).
std::string latest_checkpoint(const std::string& run_dir);

}  // namespace chute
