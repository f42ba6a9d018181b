#pragma once
// The paper's instrument: depth profiles averaged over the measuring stages (after the steady
// onset when the run is steady), with block-jackknife errors, the derived numbers (depth
// averages, ζ, flow height, Bagnold fit, T maximum), dissipation by mechanism, stresses and
// μ(I); written to profiles.h5 / profiles.csv and summary.json.
#include <string>

#include "measure/block_accumulator.hpp"
#include "measure/observer.hpp"
#include "measure/profile_estimators.hpp"
#include "measure/profile_sampler.hpp"
#include "measure/regime.hpp"
#include "measure/timeseries_observer.hpp"

namespace chute {

struct ProfileOptions {
  std::int64_t interval = 1;  // steps
  SamplerOptions sampler;
  EstimatorContext est;       // theta_deg is taken from the measured snapshots
  int blocks = 16;            // jackknife blocks (between blocks and 2 × blocks are kept)
  std::int64_t block_samples = 1;  // samples per block at least (a minimum block duration)
  bool wait_steady = true;    // steady runs: average only from the steady onset (not with converge_tol)
  double converge_tol = 0.0;  // relative error of the depth averages that ends a stage early
};

struct ProfileReport {
  bool has_data = false;
  ProfileResult value, error;
  std::size_t from_chunk = 0, blocks = 0;
  std::int64_t samples = 0;
  double t_start = 0, t_end = 0;
  double theta_deg = 0;
  RegimeVerdict verdict;
  bool from_steady_onset = false;
  // Exact rates over the window from the engine's energy tallies, per unit base area.
  double exact_sliding = 0, exact_normal = 0, exact_tangential = 0, exact_gravity = 0;
  // The depth averages' drift over the window (per 1000 time units) and its error: phi, vx,
  // T, Zc, chi in that order (chunk_trend over the window's blocks; report() only, not the
  // convergence test's reports).
  ChunkTrend drift;
};

class ProfileObserver : public Observer {
 public:
  // series may be null (then no regime is known and every measured sample is averaged).
  ProfileObserver(ProfileOptions o, const TimeSeriesObserver* series);
  const char* name() const override { return "profiles"; }
  std::int64_t interval() const override { return opt_.interval; }
  // Contacts are recorded only in measuring stages (the runner asks before each sample).
  bool needs_contacts() const override { return in_measuring_stage_; }
  void stage_begin(const Snapshot& s) override { in_measuring_stage_ = s.measuring; }
  void observe(const Snapshot& s) override;
  void finish(const Snapshot& s, nlohmann::json& summary) override;
  void save(Archive& a) const override;
  void load(const Archive& a) override;

  ProfileReport report() const;
  // True once every depth average has a relative error <= converge_tol over >= blocks blocks.
  bool converged() const;
  const BlockAccumulator& accumulator() const { return acc_; }
  const ProfileOptions& options() const { return opt_; }
  const TimeSeriesObserver* series() const { return series_; }

 private:
  ProfileReport report_from(std::size_t from_chunk, const RegimeVerdict& v, bool steady) const;
  EstimatorContext estimator_context() const;
  ProfileOptions opt_;
  const TimeSeriesObserver* series_;
  BlockAccumulator acc_;
  ProfileSample sample_;
  double theta_deg_ = 0.0;
  bool in_measuring_stage_ = true;
};

// summary.json entries of a report (averages, bagnold, H_measured, T_max_z, dissipation, ...).
void add_profile_summary(const ProfileReport& r, const ProfileOptions& o, nlohmann::json& summary);

}  // namespace chute
