#include "measure/layer_averages.hpp"

#include <cmath>
#include <limits>

namespace chute {

namespace {
ProfileSums sums_of(const ProfileSample& one) {
  ProfileSums sums;
  sums.samples = 1;
  sums.channels = one.channels;
  sums.nbins = one.nbins;
  sums.bins = one.bins;
  sums.globals = one.globals;
  return sums;
}
}  // namespace

LayerAverages layer_averages_of(const Derived& d, double t) {
  LayerAverages a;
  a.t = t;
  a.phi = d.phi;
  a.vx = d.vx;
  a.T = d.T;
  a.Zc = d.Zc;
  a.chi = d.chi;
  a.zeta = d.zeta;
  a.H = d.H_measured;
  return a;
}

LayerEstimator::LayerEstimator(SamplerOptions sampler, EstimatorContext est)
    : sampler_(std::move(sampler)), est_(std::move(est)) {
  est_.bins = sampler_.bins;
  est_.n_hist = sampler_.n_hist;
}

Derived LayerEstimator::estimate(const ProfileSums& sums, double theta_deg, double mu) const {
  EstimatorContext c = est_;
  c.theta_deg = theta_deg;
  c.mu = mu;
  return estimate_profiles(sums, c).der;
}

LayerAverages LayerEstimator::instant(const Snapshot& s) const {
  ProfileSample one;
  sample_profiles(s, sampler_, one);
  const ProfileSums sums = sums_of(one);
  LayerAverages a = layer_averages_of(estimate(sums, s.theta_deg, s.model.mu), s.time);
  if (!s.contacts) a.Zc = a.chi = a.zeta = std::numeric_limits<double>::quiet_NaN();
  return a;
}


LayerAverages LayerRolling::add(const Snapshot& s) {
  samples_.emplace_back();
  est_.sample(s, samples_.back());
  while (samples_.size() > frames_) samples_.pop_front();
  ProfileSums total;
  for (const ProfileSample& p : samples_) total.add(sums_of(p));
  LayerAverages a = layer_averages_of(est_.estimate(total, s.theta_deg, s.model.mu), s.time);
  if (!s.contacts) a.Zc = a.chi = a.zeta = std::numeric_limits<double>::quiet_NaN();
  return a;
}

LayerWindow::LayerWindow(const LayerEstimator& est, int max_blocks, std::int64_t block_samples)
    : est_(est), max_blocks_(max_blocks), block_samples_(block_samples),
      acc_(est.channels(), max_blocks, block_samples) {}

void LayerWindow::add(const Snapshot& s) {
  est_.sample(s, scratch_);
  acc_.add(scratch_, s.time, s.energy);
  theta_deg_ = s.theta_deg;
  mu_ = s.model.mu;
}

void LayerWindow::clear() { acc_ = BlockAccumulator(est_.channels(), max_blocks_, block_samples_); }

LayerWindow::Result LayerWindow::result() const {
  Result r;
  const auto& ch = acc_.chunks();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.error = LayerAverages{nan, nan, nan, nan, nan, nan, nan, nan};
  r.value = r.error;
  if (ch.empty()) return r;
  r.blocks = ch.size();
  r.samples = acc_.samples();
  r.t_start = ch.front().t_first;
  r.t_end = ch.back().t_last;
  const auto as_vector = [](const Derived& d) {
    return std::vector<double>{d.phi, d.vx, d.T, d.Zc, d.chi, d.zeta, d.H_measured};
  };
  const auto estimate = [&](const ProfileSums& s) { return as_vector(est_.estimate(s, theta_deg_, mu_)); };
  r.value = layer_averages_of(est_.estimate(acc_.total(0), theta_deg_, mu_), r.t_end);
  const Estimate e = jackknife(ch, 0, estimate);
  if (e.error.size() == 7) r.error = LayerAverages{r.t_end, e.error[0], e.error[1], e.error[2], e.error[3],
                                                   e.error[4], e.error[5], e.error[6]};
  return r;
}

}  // namespace chute
