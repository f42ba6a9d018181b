#include "measure/depth_average.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace chute {

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
}

std::vector<double> moving_average(const std::vector<double>& v, int width) {
  const int n = static_cast<int>(v.size()), h = std::max(0, width / 2);
  std::vector<double> out(n, kNaN);
  for (int k = 0; k < n; ++k) {
    double s = 0;
    int c = 0;
    for (int q = std::max(0, k - h); q <= std::min(n - 1, k + h); ++q)
      if (std::isfinite(v[q])) {
        s += v[q];
        ++c;
      }
    if (c) out[k] = s / c;
  }
  return out;
}

std::vector<double> local_slope(const std::vector<double>& z, const std::vector<double>& v,
                                double half_width) {
  const std::size_t n = v.size();
  std::vector<double> out(n, kNaN);
  for (std::size_t k = 0; k < n; ++k) {
    double sz = 0, sv = 0, szz = 0, szv = 0;
    int c = 0;
    for (std::size_t q = 0; q < n; ++q) {
      if (std::fabs(z[q] - z[k]) > half_width + 1e-12 || !std::isfinite(v[q])) continue;
      const double dz = z[q] - z[k];
      sz += dz;
      sv += v[q];
      szz += dz * dz;
      szv += dz * v[q];
      ++c;
    }
    const double den = c * szz - sz * sz;
    if (c >= 2 && den > 0) out[k] = (c * szv - sz * sv) / den;
  }
  return out;
}

double volume_quantile(const DepthBins& b, const std::vector<double>& phi, double q) {
  const int k0 = b.first_above_base(), n = static_cast<int>(phi.size());
  double total = 0;
  for (int k = k0; k < n; ++k)
    if (std::isfinite(phi[k])) total += phi[k] * b.width;
  if (!(total > 0)) return kNaN;
  const double target = q * total;
  double cum = 0;
  for (int k = k0; k < n; ++k) {
    const double add = std::isfinite(phi[k]) ? phi[k] * b.width : 0.0;
    if (cum + add >= target && add > 0) return b.lo(k) + b.width * (target - cum) / add;
    cum += add;
  }
  return b.hi(n - 1);
}

double surface_height(const DepthBins& b, const std::vector<double>& sm, double level) {
  const int k0 = b.first_above_base();
  for (int k = static_cast<int>(sm.size()) - 1; k >= k0; --k) {
    if (!(std::isfinite(sm[k]) && sm[k] >= level)) continue;
    // Between this bin's centre (>= level) and the next one up (< level, or beyond the data).
    const double above = (k + 1 < static_cast<int>(sm.size()) && std::isfinite(sm[k + 1])) ? sm[k + 1] : 0.0;
    if (sm[k] == above) return b.centre(k);
    return b.centre(k) + b.width * (sm[k] - level) / (sm[k] - above);
  }
  return kNaN;
}

double interval_average(const DepthBins& b, const std::vector<double>& v, double z0, double z1) {
  if (!(z1 > z0)) return kNaN;
  double s = 0, w = 0;
  for (int k = 0; k < static_cast<int>(v.size()); ++k) {
    const double o = std::min(z1, b.hi(k)) - std::max(z0, b.lo(k));
    if (o <= 0 || !std::isfinite(v[k])) continue;
    s += o * v[k];
    w += o;
  }
  return w > 0 ? s / w : kNaN;
}

void interval_maximum(const DepthBins& b, const std::vector<double>& v, double z0, double z1,
                      double* z_at, double* v_max) {
  int best = -1;
  for (int k = 0; k < static_cast<int>(v.size()); ++k) {
    const double zc = b.centre(k);
    if (zc < z0 || zc > z1 || !std::isfinite(v[k])) continue;
    if (best < 0 || v[k] > v[best]) best = k;
  }
  *z_at = *v_max = kNaN;
  if (best < 0) return;
  *z_at = b.centre(best);
  *v_max = v[best];
  if (best > 0 && best + 1 < static_cast<int>(v.size()) && std::isfinite(v[best - 1]) &&
      std::isfinite(v[best + 1])) {
    const double a = v[best - 1], c = v[best + 1], m = v[best];
    const double den = a - 2 * m + c;
    if (den < 0) {
      const double off = 0.5 * (a - c) / den;  // in bins, within [-0.5, 0.5] for a true peak
      if (std::fabs(off) <= 0.5) {
        *z_at += off * b.width;
        *v_max = m - 0.25 * (a - c) * off;
      }
    }
  }
}

}  // namespace chute
