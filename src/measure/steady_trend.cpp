#include "measure/steady_trend.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace chute {

const char* to_string(Trend t) {
  switch (t) {
    case Trend::Steady: return "steady";
    case Trend::Rising: return "rising";
    case Trend::Falling: return "falling";
    case Trend::Undecided: return "undecided";
    case Trend::TooShort: return "too_short";
  }
  return "?";
}

namespace {
// Means of consecutive blocks of length `block` ending at t_to (the oldest, partial block dropped).
void block_means(const std::vector<double>& t, const std::vector<double>& y, double t_from, double t_to,
                 double block, std::vector<double>& tc, std::vector<double>& ym) {
  const int nb = static_cast<int>(std::floor((t_to - t_from) / block + 1e-9));
  std::vector<double> sum(std::size_t(std::max(nb, 0)), 0.0), st(sum.size(), 0.0);
  std::vector<int> n(sum.size(), 0);
  if (nb <= 0) return;
  const double a = t_to - nb * block;
  for (auto r = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), a) - t.begin());
       r < t.size() && t[r] <= t_to; ++r) {
    if (!std::isfinite(y[r])) continue;
    const int k = std::min(nb - 1, static_cast<int>((t[r] - a) / block));
    sum[std::size_t(k)] += y[r];
    st[std::size_t(k)] += t[r];
    ++n[std::size_t(k)];
  }
  for (std::size_t k = 0; k < sum.size(); ++k)
    if (n[k] > 0) {
      tc.push_back(st[k] / n[k]);
      ym.push_back(sum[k] / n[k]);
    }
}
}  // namespace

TrendVerdict trend_test(const std::vector<double>& t, const std::vector<double>& y, double t_to,
                        const TrendParams& p, double floor) {
  TrendVerdict v;
  v.window = p.window;
  std::vector<double> tc, ym;
  block_means(t, y, t_to - p.window, t_to, p.block, tc, ym);
  v.blocks = static_cast<int>(tc.size());
  // Four blocks are the fewest that give the slope's error two degrees of freedom beyond the fit.
  if (v.blocks < 4 || (t.empty() || t.front() > t_to - p.window + p.block)) {
    v.trend = Trend::TooShort;
    v.reason = "the trailing window of " + std::to_string(p.window) + " time units is not filled yet";
    return v;
  }
  const double n = double(v.blocks);
  double mt = 0, my = 0;
  for (std::size_t k = 0; k < tc.size(); ++k) {
    mt += tc[k];
    my += ym[k];
  }
  mt /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < tc.size(); ++k) {
    sxx += (tc[k] - mt) * (tc[k] - mt);
    sxy += (tc[k] - mt) * (ym[k] - my);
  }
  v.mean = my;
  v.slope = sxx > 0 ? sxy / sxx : 0.0;
  double ss = 0;
  for (std::size_t k = 0; k < tc.size(); ++k) {
    const double r = ym[k] - my - v.slope * (tc[k] - mt);
    ss += r * r;
  }
  v.slope_err = sxx > 0 ? std::sqrt(ss / (n - 2.0) / sxx) : 0.0;
  const double scale = std::max(std::fabs(my), floor);
  v.drift = v.slope * p.horizon / scale;
  v.drift_bound = (std::fabs(v.slope) + p.z * v.slope_err) * p.horizon / scale;
  const double lo = (v.slope - p.z * v.slope_err) * p.horizon / scale;
  const double hi = (v.slope + p.z * v.slope_err) * p.horizon / scale;
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "trend over the last %g time units: %.3g%% per %g time units (bound %.3g%%, tolerance %g%%)",
                p.window, 100 * v.drift, p.horizon, 100 * v.drift_bound, 100 * p.tol);
  v.reason = buf;
  if (v.drift_bound <= p.tol)
    v.trend = Trend::Steady;
  else if (lo > 0 && v.drift > p.tol)
    v.trend = Trend::Rising;
  else if (hi < 0 && v.drift < -p.tol)
    v.trend = Trend::Falling;
  else
    v.trend = Trend::Undecided;
  return v;
}

TrendVerdict trend_test_growing(const std::vector<double>& t, const std::vector<double>& y, double t_from,
                                double t_to, const TrendParams& p, double floor) {
  const TrendVerdict base = trend_test(t, y, t_to, p, floor);
  TrendParams q = p;
  // (1e-9: a window that fits exactly is tried, whatever the rounding of t_to − t_from)
  while (base.trend != Trend::Steady && 2.0 * q.window <= std::min(p.max_window, t_to - t_from) * (1 + 1e-9)) {
    q.window *= 2.0;
    const TrendVerdict longer = trend_test(t, y, t_to, q, floor);
    if (longer.trend == Trend::Steady) return longer;
  }
  return base;
}

namespace {
double mean_over(const std::vector<double>& t, const std::vector<double>& y, double a, double b, int* count) {
  double s = 0;
  int n = 0;
  for (auto r = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), a) - t.begin());
       r < t.size() && t[r] <= b; ++r)
    if (std::isfinite(y[r])) {
      s += y[r];
      ++n;
    }
  if (count) *count = n;
  return n > 0 ? s / n : NAN;
}
}  // namespace

bool arrested_for_good(const std::vector<double>& t, const std::vector<double>& ke, double t_to,
                       const ArrestParams& p) {
  if (t.empty() || t.front() > t_to - p.decay_window) return false;
  int n = 0;
  const double tail = mean_over(t, ke, t_to - p.arrest_time, t_to, &n);
  if (n < 2 || !(tail <= p.ke_arrest)) return false;
  // Not rising: the last quarter of the decay window has no more energy than the quarter before
  // it, nor than the first quarter (a flow that dipped and is picking up again fails this).
  const double q = 0.25 * p.decay_window;
  int n1 = 0, n3 = 0, n4 = 0;
  const double first = mean_over(t, ke, t_to - p.decay_window, t_to - p.decay_window + q, &n1);
  const double third = mean_over(t, ke, t_to - 2 * q, t_to - q, &n3);
  const double last = mean_over(t, ke, t_to - q, t_to, &n4);
  return n1 > 0 && n3 > 0 && n4 > 0 && last <= third && last <= first;
}

bool flow_sustained(const std::vector<double>& t, const std::vector<double>& ke, double t_from, double t_to,
                    const FlowParams& p) {
  if (t_to - t_from < p.min_time) return false;
  int n = 0;
  const double m = mean_over(t, ke, t_to - p.trend.window, t_to, &n);
  if (n < 4 || !(m > p.flow_ke)) return false;
  const TrendVerdict v = trend_test(t, ke, t_to, p.trend, p.flow_ke);
  return v.trend == Trend::Steady || v.trend == Trend::Rising;
}

}  // namespace chute
