#pragma once
// Depth averages of the flowing layer (⟨φ⟩, ⟨V_x⟩, ⟨T⟩, ⟨Z_c⟩, ⟨χ⟩, ζ) exactly as the profile
// module defines them: the snapshot is binned in depth by the profile sampler, T is Eq. (1) in
// each bin (fluctuations about that bin's own mean velocity, so the shear profile is not
// counted as agitation), and the bins are averaged over [0, H_measured] by the profile
// estimator. Two uses: one instant (the live picture's numbers and charts), and a window of
// instants with block-jackknife errors (the paradox panel's steady averages, the demo probe).
#include <algorithm>
#include <cstdint>
#include <deque>

#include "measure/snapshot.hpp"
#include "measure/block_accumulator.hpp"
#include "measure/profile_estimators.hpp"
#include "measure/profile_sampler.hpp"

namespace chute {

struct LayerAverages {
  double t = 0;  // time of the instant, or the window's last sample
  double phi = 0, vx = 0, T = 0, Zc = 0, chi = 0, zeta = 0;  // NaN where undefined (Z_c, χ without contacts)
  double H = 0;  // measured flow height, d
};
LayerAverages layer_averages_of(const Derived& d, double t);

class LayerEstimator {
 public:
  // The profile module's sampler and estimator settings (profile_options() of the scene).
  LayerEstimator(SamplerOptions sampler, EstimatorContext est);
  // One snapshot: θ and μ are taken from it.
  LayerAverages instant(const Snapshot& s) const;
  // The raw sums of one snapshot (what a window accumulates).
  void sample(const Snapshot& s, ProfileSample& out) const { sample_profiles(s, sampler_, out); }
  // The estimate from totalled sums at slope theta_deg and friction mu.
  Derived estimate(const ProfileSums& sums, double theta_deg, double mu) const;
  int channels() const { return chan::count(sampler_.n_hist); }

 private:
  SamplerOptions sampler_;
  EstimatorContext est_;
};

// Time averages over the instants added since the last clear(): the pooled sums go through
// the same estimator (so a window over the profile module's samples gives its numbers), with
// block-jackknife standard errors over chunks of at least block_samples samples.
class LayerWindow {
 public:
  LayerWindow(const LayerEstimator& est, int max_blocks, std::int64_t block_samples);
  void add(const Snapshot& s);
  void clear();
  std::int64_t samples() const { return acc_.samples(); }

  struct Result {
    LayerAverages value, error;  // error NaN with fewer than two blocks
    std::size_t blocks = 0;
    std::int64_t samples = 0;
    double t_start = 0, t_end = 0;
  };
  Result result() const;

 private:
  const LayerEstimator& est_;
  int max_blocks_;
  std::int64_t block_samples_;
  BlockAccumulator acc_;
  ProfileSample scratch_;
  double theta_deg_ = 0, mu_ = 0;
};

// The same over the last `frames` instants only (a moving window, for the live numbers and
// charts): one snapshot's bins hold few grains, so its own T is biased low by about one part
// in the grains per bin; pooling a few frames, as the profile module pools its samples, is not.
class LayerRolling {
 public:
  LayerRolling(const LayerEstimator& est, std::size_t frames) : est_(est), frames_(std::max<std::size_t>(1, frames)) {}
  // Adds s (dropping the oldest beyond `frames`) and returns the pooled averages.
  LayerAverages add(const Snapshot& s);
  void clear() { samples_.clear(); }
  std::size_t size() const { return samples_.size(); }

 private:
  const LayerEstimator& est_;
  std::size_t frames_;
  std::deque<ProfileSample> samples_;
};

}  // namespace chute
