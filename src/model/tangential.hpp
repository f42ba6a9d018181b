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
    const Vec3 s_old = s;
    s += g.vt * g.dt;  // written as before so the trajectory stays bit for bit the same
    const double gt = gamma_t * g.meff;
    Vec3 ft = -k_t * s - gt * g.vt;
    const double limit = mu * std::fabs(fn);
    const double ft2 = ft.squaredNorm();
    if (ft2 > limit * limit) {
      // Sliding: scale the force onto the Coulomb limit and re-derive the spring from it.
      out.sliding = true;
      const double scale = limit / std::sqrt(ft2);
      ft *= scale;
      s = (ft + gt * g.vt) * (-1.0 / k_t);
      // Energy lost to the cap: the spring force's work over the step taken as velocity
      // Verlet does (mean of the forces at both ends, so exactly zero for a sticking spring),
      // minus the change of the spring's energy; μ|F_n||v_t| dt in steady sliding. (Counting
      // the trial spring energy removed instead over-counts by ½ k_t |v_t dt|² per step:
      // 5-10 % of the friction loss at dt = t_c/25, seen as an energy balance off by that.)
      out.diss_sliding = 0.5 * k_t * (s_old + s).dot(g.vt) * g.dt -
                         0.5 * k_t * (s.squaredNorm() - s_old.squaredNorm());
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
