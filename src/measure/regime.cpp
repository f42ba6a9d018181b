#include "measure/regime.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace chute {

const char* to_string(Regime r) {
  switch (r) {
    case Regime::Arrested: return "arrested";
    case Regime::Steady: return "steady";
    case Regime::Accelerating: return "accelerating";
    case Regime::Transient: return "transient";
  }
  return "?";
}

Drift halves_drift(const std::vector<double>& t, const std::vector<double>& ke,
                   const std::vector<double>& vx, double a, double b, double v_floor) {
  const double mid = 0.5 * (a + b);
  double s1v = 0, s2v = 0, s1k = 0, s2k = 0;
  int n1 = 0, n2 = 0;
  const auto r0 = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), a) - t.begin());
  for (std::size_t r = r0; r < t.size() && t[r] <= b; ++r) {
    if (!std::isfinite(vx[r]) || !std::isfinite(ke[r])) continue;
    if (t[r] < mid) {
      s1v += vx[r];
      s1k += ke[r];
      ++n1;
    } else {
      s2v += vx[r];
      s2k += ke[r];
      ++n2;
    }
  }
  Drift d;
  d.samples = n1 + n2;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (n1 == 0 || n2 == 0) {
    d.vx = d.ke = d.vx_mean = d.ke_mean = nan;
    return d;
  }
  d.ke_first = s1k / n1;
  d.ke_second = s2k / n2;
  d.vx_mean = (s1v + s2v) / (n1 + n2);
  d.ke_mean = (s1k + s2k) / (n1 + n2);
  d.vx = (s2v / n2 - s1v / n1) / std::max(std::fabs(d.vx_mean), v_floor);
  d.ke = d.ke_mean > 0 ? (s2k / n2 - s1k / n1) / d.ke_mean : 0.0;
  return d;
}

namespace {
bool passes(const Drift& d, const RegimeParams& p) {
  return d.samples >= 4 && std::fabs(d.vx) <= p.drift_tol && std::fabs(d.ke) <= p.ke_drift_tol;
}

// Earliest t0 on the grid t_from + k·step from which every window of length w that starts on
// the grid (and the final trailing window) passes the steady test.
double steady_onset(const std::vector<double>& t, const std::vector<double>& ke,
                    const std::vector<double>& vx, double t_from, double t_to, double w,
                    double step, double v_floor, const RegimeParams& p) {
  std::vector<double> starts;
  for (double a = t_from; a < t_to - w - 1e-9; a += step) starts.push_back(a);
  starts.push_back(t_to - w);
  std::vector<char> ok(starts.size());
  for (std::size_t k = 0; k < starts.size(); ++k)
    ok[k] = passes(halves_drift(t, ke, vx, starts[k], starts[k] + w, v_floor), p);
  double onset = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = starts.size(); k-- > 0;) {
    if (!ok[k]) break;
    onset = starts[k];
  }
  return onset;
}
}  // namespace

RegimeVerdict classify_regime(const std::vector<double>& t, const std::vector<double>& ke,
                              const std::vector<double>& vx, double t_from, double t_to,
                              const RegimeParams& p) {
  RegimeVerdict v;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  v.t_from = t_from;
  v.t_to = t_to;
  v.steady_onset = nan;
  v.window = std::min(p.window, t_to - t_from);
  const double a = t_to - v.window;
  // Velocities below the scale of the arrest threshold are not divided by.
  const double v_floor = std::sqrt(2.0 * p.ke_arrest);
  const Drift d = halves_drift(t, ke, vx, a, t_to, v_floor);
  v.samples = d.samples;
  v.drift_vx = d.vx;
  v.drift_ke = d.ke;
  v.vx_mean = d.vx_mean;
  v.ke_mean = d.ke_mean;
  char buf[200];

  // Arrest: the mean kinetic energy over the last arrest_time (at least two samples) below
  // the threshold. The mean, not every sample: a settled soft pile still rattles now and then.
  int tail = 0;
  double tail_ke = 0;
  const double t_tail = std::max(t_from, t_to - p.arrest_time);
  for (auto r = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t_tail) - t.begin());
       r < t.size() && t[r] <= t_to; ++r)
    if (std::isfinite(ke[r])) {
      ++tail;
      tail_ke += ke[r];
    }
  if (tail >= 2 && tail_ke / tail <= p.ke_arrest && t_to - t_from >= p.arrest_time) {
    v.regime = Regime::Arrested;
    std::snprintf(buf, sizeof buf, "mean kinetic energy per grain %.3g below %g over the last %g time units",
                  tail_ke / tail, p.ke_arrest, p.arrest_time);
    v.reason = buf;
    return v;
  }
  if (d.samples < 4) {
    v.regime = Regime::Transient;
    v.reason = "too few samples to judge";
    return v;
  }
  if (d.vx > p.drift_tol && d.ke > 0) {
    v.regime = Regime::Accelerating;
    std::snprintf(buf, sizeof buf, "V_x grew by %.3g%% between the halves of the last %g time units (tolerance %g%%)",
                  100 * d.vx, v.window, 100 * p.drift_tol);
    v.reason = buf;
    return v;
  }
  if (passes(d, p)) {
    v.regime = Regime::Steady;
    std::snprintf(buf, sizeof buf, "V_x changed by %.3g%% and KE by %.3g%% between the halves of the last %g time units",
                  100 * d.vx, 100 * d.ke, v.window);
    v.reason = buf;
    // Steady onset: from there on, every window of the same length is steady too.
    v.steady_onset = steady_onset(t, ke, vx, t_from, t_to, v.window,
                                  std::max(1e-9, p.onset_step * v.window), v_floor, p);
    if (!std::isfinite(v.steady_onset)) v.steady_onset = a;
    return v;
  }
  v.regime = Regime::Transient;
  std::snprintf(buf, sizeof buf, "neither steady nor accelerating: V_x changed by %.3g%%, KE by %.3g%% over the last %g time units",
                100 * d.vx, 100 * d.ke, v.window);
  v.reason = buf;
  return v;
}

}  // namespace chute
