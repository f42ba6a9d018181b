#include "chute/chute_config.hpp"

#include <algorithm>
#include <cmath>

#include "engine/grains.hpp"
#include "model/contact_time.hpp"
#include "model/damping.hpp"

namespace chute {

double ChuteConfig::density() const { return density_for_unit_mean_mass(d_min, d_max); }

std::size_t ChuteConfig::flowing_count() const {
  return static_cast<std::size_t>(std::llround(h_nominal * box.lx * box.ly));
}

double gamma_per_mass_for(double k_n, double e_n) {
  const double meff = 0.5;
  return 2.0 * RestitutionDamping::factor(e_n) * std::sqrt(meff * k_n) / meff;
}

StepLimits step_limits(const ModelParams& m, double d_min, double d_max) {
  const double rho = density_for_unit_mean_mass(d_min, d_max);
  const double m_min = rho * M_PI / 6.0 * d_min * d_min * d_min;
  const double meff_min = 0.5 * m_min, meff_mean = 0.5;
  StepLimits s{};
  auto tc = [&](double meff) {
    switch (m.damping) {
      case DampingKind::Restitution: return contact_time(m.k_n, meff, m.e_n);
      case DampingKind::PerMass: {
        const double gamma = m.gamma_n * meff;
        const double w0 = std::sqrt(m.k_n / meff), beta = gamma / (2 * meff);
        return beta < w0 ? contact_time_gamma(m.k_n, meff, gamma) : M_PI / w0;
      }
      case DampingKind::None: return M_PI * std::sqrt(meff / m.k_n);
    }
    return 0.0;
  };
  s.t_contact_mean = tc(meff_mean);
  s.t_contact_min = tc(meff_min);
  // Normal and tangential (with rotation: effective tangential mass 2/7 m_eff) frequencies.
  const double wn = std::sqrt(m.k_n / meff_min);
  const double wt = std::sqrt(3.5 * m.k_t / meff_min);
  double zeta = 0.0;
  if (m.damping == DampingKind::Restitution) zeta = RestitutionDamping::factor(m.e_n);
  if (m.damping == DampingKind::PerMass) zeta = 0.5 * m.gamma_n * std::sqrt(meff_min / m.k_n);
  s.dt_stable = std::min(stability_bound(wn, zeta), stability_bound(wt, 0.0));
  return s;
}

}  // namespace chute
