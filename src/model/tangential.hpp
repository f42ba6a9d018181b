#pragma once
// Tangential parts. Each declares the size of the history it needs per contact.
#include <cmath>

#include "model/contact_state.hpp"

namespace chute {

// μ = 0: no tangential force, no history, no Coulomb branch.
struct Frictionless {
  static constexpr int history_size = 0;
  void apply(const ContactGeometry&, ContactHistory, double /*fn*/, ContactResult&) const {}
};

// Linear spring + dashpot on the accumulated tangential displacement δ_t, capped by
// Coulomb: |F_t| ≤ μ |F_n|. δ_t is kept in the current tangent plane (rotated with the
// contact, magnitude preserved), then truncated to the Coulomb cone when the cap is hit.
struct CoulombHistory {
  static constexpr int history_size = 3;
  double k_t, gamma_t, mu;  // gamma_t is per unit effective mass, as in LAMMPS

  void apply(const ContactGeometry& g, ContactHistory h, double fn, ContactResult& out) const {
    Vec3 s(h.shear[0], h.shear[1], h.shear[2]);
    // Rotate the stored displacement into the present tangent plane, keeping its length.
    const double s2 = s.squaredNorm();
    if (s2 > 0.0) {
      s -= s.dot(g.n) * g.n;
      const double t2 = s.squaredNorm();
      if (t2 > 0.0) s *= std::sqrt(s2 / t2);
    }
    s += g.vt * g.dt;
    const double gt = gamma_t * g.meff;
    Vec3 ft = -k_t * s - gt * g.vt;
    const double limit = mu * std::fabs(fn);
    const double ft2 = ft.squaredNorm();
    const double e_trial = 0.5 * k_t * s.squaredNorm();
    if (ft2 > limit * limit) {
      // Sliding: scale the force onto the Coulomb limit and re-derive the spring from it.
      out.sliding = true;
      const double scale = limit / std::sqrt(ft2);
      ft *= scale;
      s = (ft + gt * g.vt) * (-1.0 / k_t);
      out.diss_sliding = e_trial - 0.5 * k_t * s.squaredNorm();
    }
    out.diss_tangential = gt * g.vt.squaredNorm() * g.dt;
    out.elastic += 0.5 * k_t * s.squaredNorm();
    out.ft = ft;
    h.shear[0] = s.x();
    h.shear[1] = s.y();
    h.shear[2] = s.z();
  }
};

}  // namespace chute
