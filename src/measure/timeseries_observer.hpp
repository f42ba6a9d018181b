#pragma once
// Records the time series over the whole run (every stage), judges the flow regime from it
// (for stage end conditions and for the run's summary); io/observer_files writes it.
#include <string>

#include "measure/observer.hpp"
#include "measure/regime.hpp"
#include "measure/steady_trend.hpp"
#include "measure/timeseries.hpp"

namespace chute {

struct TimeSeriesOptions {
  std::int64_t interval = 1;  // steps
  RegimeParams regime;
  TrendParams trend;          // the relaxation test of until = "relaxed" (steady_trend.hpp)
  double arrest_decay_window = 20.0;  // arrest for good: KE not rising over this (sqrt(d/g))
  FlowParams flow;            // a sustained flow, for until = "decided"
  // Blocks of the trend over the measured window (trend_over_last_stage): at least as long as
  // the error's blocks (profiles.block_time), which are longer than the flow's correlation
  // time; 10 τ blocks understate the slope's error where V_x wanders over a hundred τ.
  double measured_block = 0.0;
};

class TimeSeriesObserver : public Observer {
 public:
  explicit TimeSeriesObserver(TimeSeriesOptions o) : opt_(std::move(o)) {}
  const char* name() const override { return "timeseries"; }
  std::int64_t interval() const override { return opt_.interval; }
  bool needs_contacts() const override { return true; }  // for the Z and χ columns
  void observe(const Snapshot& s) override { series_.append(s); }
  void stage_begin(const Snapshot& s) override;
  void finish(const Snapshot& s, nlohmann::json& summary) override;
  void save(Archive& a) const override;
  void load(const Archive& a) override;

  const TimeSeries& series() const { return series_; }
  const RegimeParams& regime_params() const { return opt_.regime; }
  // The run's regime: over the measuring rows, or over the last stage if none measured.
  RegimeVerdict final_verdict() const;
  // Over the current stage up to now (stage end conditions).
  RegimeVerdict stage_verdict(double now) const;
  bool arrested_now(double now) const;
  // Steady over a full window inside the current stage.
  bool steady_now(double now) const;
  // Relaxed (until = "relaxed"): the trend test passes on V_x and on the kinetic energy (at twice
  // the tolerance: KE ∝ V²) over a trailing window that lies wholly inside the current stage.
  bool relaxed_now(double now) const;
  // The trend test (V_x, KE) over the whole current stage up to now: {"steady", "vx", "ke"}.
  nlohmann::json trend_over_last_stage(double now) const;
  TrendVerdict trend_now(double now, bool kinetic_energy) const;
  // Arrested for good, not paused (steady_trend.hpp), judged inside the current stage.
  bool arrested_for_good_now(double now) const;
  // A sustained flow (steady_trend.hpp), judged inside the current stage.
  bool sustained_now(double now) const;

 private:
  TrendVerdict trend_of(double now, bool kinetic_energy, TrendParams p) const;
  TimeSeriesOptions opt_;
  TimeSeries series_;
  double stage_start_ = 0.0;
  double prev_stage_start_ = 0.0;  // start of the stage before the current one (summary "stopping")
  bool resumed_ = false;  // after load(): the first stage_begin continues the saved stage
};

nlohmann::json verdict_json(const RegimeVerdict& v);

// Strings through the numeric Archive: one character code per value, names joined by '\n'.
std::vector<double> encode_strings(const std::vector<std::string>& s);
std::vector<std::string> decode_strings(const std::vector<double>& v);

}  // namespace chute
