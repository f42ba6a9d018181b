#pragma once
// θ_stop(H) by bisection (docs/sweeps.md, "Bisection"): a sweep file with a [bisect] table
// brackets, for every combination of its [[vary]] values (the heights of Fig. 2), the angle below
// which the flow stops, to a given width, instead of running a whole grid of angles.
//
// Each bracket is one unit of work, run on chains from flowing states: the first run, at the
// steepest angle, runs the normal protocol (it must flow); every next angle starts from the final
// state of the lowest angle known to flow (initial_state, no erase stage), so the flow is brought
// down to the angle as the paper's protocol does, and it either stops (arrested for good) or is
// confirmed as a sustained flow (`until = "decided"`, docs/measurements.md). The bracket halves each
// run until it is no wider than `width`; if the lowest angle was never seen to arrest, it is run
// last to close the bracket.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "studies/sweep/sweep_exec.hpp"
#include "studies/sweep/sweep_plan.hpp"
#include "studies/sweep/sweep_spec.hpp"

namespace chute {

enum class Outcome { Flowing, Arrested, Undecided };
Outcome outcome_of(const std::string& flow);  // "flowing", "arrested", else undecided

// The pure bisection: which angle to run next, from the outcomes so far.
class Bisection {
 public:
  Bisection(double from, double to, double width) : hi_(from), lo_(to), width_(width) {}
  // The next angle to run, or nothing when the bracket is closed (or cannot be).
  std::optional<double> next() const;
  void record(double angle, Outcome o);
  // The angle whose final state the next run starts from (the lowest one seen flowing), if any.
  std::optional<double> warm_start() const { return hi_seen_ ? std::optional<double>(hi_) : std::nullopt; }
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  bool closed() const { return hi_seen_ && lo_seen_ && hi_ - lo_ <= width_ + 1e-9; }
  // "bracketed", "above the range" (the steepest angle arrested), "below the range" (the lowest
  // angle flowed), "undecided at <angle>" (a run neither arrested nor flowed), "" while running.
  const std::string& status() const { return status_; }
  int runs() const { return runs_; }

 private:
  double hi_, lo_, width_;
  bool hi_seen_ = false, lo_seen_ = false;
  int runs_ = 0;
  std::string status_;
};

// Runs every bracket of the sweep (its [bisect] table: SweepSpec::bisect) (s.points are the [[vary]] combinations; the runs are added to
// `runs` as points named <point>_<name><angle>, with their plans and results), up to `jobs` at
// once locally. Resumable: a run whose folder holds a finished run of the same scene is reused.
struct BisectRun {
  SweepSpec runs;                      // the runs made, as points of a sweep (for the table)
  std::vector<PointPlan> plans;
  std::vector<PointResult> results;
  std::vector<Bisection> brackets;     // one per [[vary]] point
};
// replay_only: read back the finished runs and start nothing (sweep --collect).
BisectRun run_bisections(const SweepSpec& s, const ExecOptions& o, std::size_t jobs, bool force,
                         const std::function<void(const std::string&)>& say, bool replay_only = false);

// theta_stop.csv of a bisection (H, the bracket, θ_stop, runs, status, fidelity) and the fit of
// tan θ_stop(H) (theta_stop_fit.json); both written to out_dir.
void write_bisection_outputs(const SweepSpec& s, const BisectRun& r, const std::string& out_dir);

}  // namespace chute
