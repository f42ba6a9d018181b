#pragma once
// Tangential parts. Each declares the size of the history it needs per contact.
#include <cmath>

#include "model/contact_state.hpp"

namespace chute {

// μ = 0: no tangential force, no history, no Coulomb branch.
struct Frictionless {
  static constexpr int history_size = 0;
  template <class G, class V, class T, class R>
  CHUTE_INLINE void apply(const G&, V& /*shear*/, const T& /*fn*/, R&) const {}
};

// Linear spring + dashpot on the accumulated tangential displacement δ_t, capped by
// Coulomb: |F_t| ≤ μ |F_n|. δ_t is kept in the current tangent plane (rotated with the
// contact, magnitude preserved), then truncated to the Coulomb cone when the cap is hit.
struct CoulombHistory {
  static constexpr int history_size = 3;
  double k_t, gamma_t, mu;  // gamma_t is per unit effective mass, as in LAMMPS

  // Written with selects instead of branches (same arithmetic), so that the contact loop
  // vectorises: every case computes every expression and keeps the one that applies.
  template <class G, class V, class T, class R>
  CHUTE_INLINE void apply(const G& g, V& shear, const T& fn, R& out) const {
    const V s0 = shear;
    // Rotate the stored displacement into the present tangent plane, keeping its length.
    const T s2 = s0.squaredNorm();
    const V sp = s0 - s0.dot(g.n) * g.n;
    const T t2 = sp.squaredNorm();
    V s = sp * choose(t2 > 0.0, lane_sqrt(s2 / t2), T(1.0));  // s2 = 0 implies sp = 0
    const V s_rot = s;
    s += g.vt * g.dt;
    const T gt = gamma_t * g.meff;
    V ft = -k_t * s - gt * g.vt;
    const T limit = mu * lane_abs(fn);
    const T ft2 = ft.squaredNorm();
    // Sliding: scale the force onto the Coulomb limit and re-derive the spring from it.
    const auto slide = ft2 > limit * limit;
    ft *= choose(slide, limit / lane_sqrt(ft2), T(1.0));
    const V s_slid = (ft + gt * g.vt) * (-1.0 / k_t);
    s = choose3(slide, s_slid, s);
    const T e_after = 0.5 * k_t * s.squaredNorm();
    out.sliding = slide;
    // Energy lost to the cap: the spring force's work over the step taken as velocity
    // Verlet does (mean of the forces at both ends, so exactly zero for a sticking spring),
    // minus the change of the spring's energy; mu|F_n||v_t| dt in steady sliding. (Counting
    // the trial spring energy removed instead over-counts by 1/2 k_t |v_t dt|^2 per step:
    // 5-10 % of the friction loss at dt = t_c/25, seen as an energy balance off by that.)
    const T work = 0.5 * k_t * (s_rot + s).dot(g.vt) * g.dt;
    out.diss_sliding = choose(slide, work - (e_after - 0.5 * k_t * s_rot.squaredNorm()), T(0.0));
    out.diss_tangential = gt * g.vt.squaredNorm() * g.dt;
    out.elastic += e_after;
    out.ft = ft;
    shear = s;
  }
};

}  // namespace chute
