#pragma once
// Normal damping parts: the dashpot coefficient γ_n of F = -γ_n v_n, chosen per pair.
#include <cmath>

#include "model/contact_state.hpp"

namespace chute {

// γ_n = 2 c sqrt(m_eff k_n) with c = -ln e / sqrt(π² + ln² e): every pair, whatever its
// masses, rebounds with exactly the target restitution e_n (see docs/physics.md).
struct RestitutionDamping {
  double c;    // dimensionless factor derived from e_n
  double k_n;  // the spring it damps
  static double factor(double e_n) {
    const double l = std::log(e_n);
    return -l / std::sqrt(M_PI * M_PI + l * l);
  }
  template <class G>
  CHUTE_INLINE auto gamma(const G& g) const { return 2.0 * c * lane_sqrt(g.meff * k_n); }
};

// LAMMPS's gran/hooke form: γ_n = γ̂ m_eff, so e_n varies with the pair's mass.
struct PerMassDamping {
  double gamma_hat;
  template <class G>
  CHUTE_INLINE auto gamma(const G& g) const { return gamma_hat * g.meff; }
};

// No dissipation in the normal direction (energy tests, elastic limits).
struct NoDamping {
  template <class G>
  CHUTE_INLINE double gamma(const G&) const { return 0.0; }
};

}  // namespace chute
