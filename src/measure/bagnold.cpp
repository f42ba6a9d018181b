#include "measure/bagnold.hpp"

#include <cmath>
#include <limits>

namespace chute {

BagnoldFit bagnold_fit(const std::vector<double>& z, const std::vector<double>& vx, double H) {
  BagnoldFit fit;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!(H > 0.0)) {
    fit.A = fit.r2 = nan;
    return fit;
  }
  double sff = 0, sfv = 0, sv = 0, svv = 0;
  for (std::size_t k = 0; k < z.size() && k < vx.size(); ++k) {
    if (!(z[k] > 0.0 && z[k] < H) || !std::isfinite(vx[k])) continue;
    const double f = std::pow(H, 1.5) - std::pow(H - z[k], 1.5);
    sff += f * f;
    sfv += f * vx[k];
    sv += vx[k];
    svv += vx[k] * vx[k];
    ++fit.points;
  }
  if (fit.points < 2 || sff <= 0.0) {
    fit.A = fit.r2 = nan;
    return fit;
  }
  fit.A = sfv / sff;
  // SS_res = Σ (v - A f)² = Σ v² - 2 A Σ f v + A² Σ f²
  const double ss_res = svv - 2 * fit.A * sfv + fit.A * fit.A * sff;
  const double ss_tot = svv - sv * sv / fit.points;
  fit.r2 = ss_tot > 0 ? 1.0 - ss_res / ss_tot : nan;
  return fit;
}

}  // namespace chute
