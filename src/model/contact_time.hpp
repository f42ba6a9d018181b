#pragma once
// Analytical results for the linear spring–dashpot: contact time, restitution, and the
// stability bound of the explicit integrator. Used to choose and check the time step.
#include <cmath>

namespace chute {

// Duration of a binary collision with restitution e (γ_n from RestitutionDamping).
inline double contact_time(double k_n, double meff, double e_n) {
  const double l = std::log(e_n);
  return std::sqrt(meff / k_n) * std::sqrt(M_PI * M_PI + l * l);
}

// Duration of a binary collision for an absolute damping coefficient γ (F = -γ v_n).
inline double contact_time_gamma(double k_n, double meff, double gamma) {
  const double w0 = std::sqrt(k_n / meff), beta = gamma / (2.0 * meff);
  return M_PI / std::sqrt(w0 * w0 - beta * beta);
}

// Largest stable step of velocity Verlet for a damped oscillator of natural frequency ω and
// damping ratio ζ: Δt_cr = (2/ω)(sqrt(1+ζ²) − ζ).
inline double stability_bound(double omega, double zeta) {
  return (2.0 / omega) * (std::sqrt(1.0 + zeta * zeta) - zeta);
}

}  // namespace chute
