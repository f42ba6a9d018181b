#pragma once
// The hot loop: one pass over the pair list evaluating a contact law, instantiated per law
// type and per "record" flag, so unused parts and unused outputs are compiled away.
#include <omp.h>

#include <cmath>
#include <vector>

#include "engine/grains.hpp"
#include "engine/pair_list.hpp"
#include "engine/snapshot.hpp"
#include "model/contact_state.hpp"

namespace chute {

struct KernelTally {
  double diss_normal = 0, diss_tangential = 0, diss_sliding = 0, elastic = 0;
  char pad[32];  // keep per-thread tallies on separate cache lines
};

struct ForceBuffers {
  std::vector<std::vector<Vec3>> f, t;  // one pair of arrays per extra thread
  std::vector<KernelTally> tally;
};

// Evaluates all contacts. Writes g.f / g.t (including gravity), updates the history and the
// touching/sliding flags in `list` (unless update_history is false: setup evaluations), adds
// this step's dissipation to `tally`, and when Record fills `records` (one per pair).
template <class L, bool Record>
void compute_forces(Grains& g, const Box& box, PairList& list, const L& law, const Vec3& grav,
                    double dt, int threads, bool update_history, ForceBuffers& buf,
                    EnergyTally& tally, double* elastic, std::vector<ContactRecord>* records) {
  const std::size_t n = g.size();
  constexpr int hs = L::history_size;
  if (static_cast<int>(buf.f.size()) < threads) {
    buf.f.resize(threads);
    buf.t.resize(threads);
  }
  buf.tally.assign(threads, KernelTally{});
  if (Record) records->resize(list.size());
  const double lx = box.lx, ly = box.ly;

#pragma omp parallel num_threads(threads)
  {
    const int tid = omp_get_thread_num();
    Vec3* F;
    Vec3* T;
    if (threads == 1) {
      F = g.f.data();
      T = g.t.data();
    } else {
      buf.f[tid].resize(n);
      buf.t[tid].resize(n);
      F = buf.f[tid].data();
      T = buf.t[tid].data();
    }
    for (std::size_t i = 0; i < n; ++i) F[i] = T[i] = Vec3::Zero();
#pragma omp barrier
    KernelTally acc;
    double hist_scratch[3] = {0, 0, 0};
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 xi = g.x[i], vi = g.v[i], wi = g.w[i];
      const double ri = g.r[i], mi = g.m[i];
      const bool fi = g.fixed[i];
      Vec3 fi_acc = Vec3::Zero(), ti_acc = Vec3::Zero();
      for (auto p = list.start[i]; p < list.start[i + 1]; ++p) {
        const auto j = list.j[p];
        const Vec3 del(xi.x() - g.x[j].x() - list.sx[p] * lx, xi.y() - g.x[j].y() - list.sy[p] * ly,
                       xi.z() - g.x[j].z());
        const double rsum = ri + g.r[j];
        const double rsq = del.squaredNorm();
        if (rsq >= rsum * rsum) {
          if (list.touching[p] && update_history) {
            list.touching[p] = 0;
            list.sliding[p] = 0;
            if constexpr (hs > 0)
              for (int k = 0; k < hs; ++k) list.history[p * hs + k] = 0.0;
          }
          if constexpr (Record) (*records)[p].i = -1;
          continue;
        }
        const double r = std::sqrt(rsq);
        ContactGeometry geo;
        geo.n = del / r;
        geo.overlap = rsum - r;
        const double mj = g.m[j];
        geo.meff = fi ? mj : (g.fixed[j] ? mi : mi * mj / (mi + mj));
        const Vec3 vr = vi - g.v[j];
        geo.vn = vr.dot(geo.n);
        const Vec3 wr = ri * wi + g.r[j] * g.w[j];
        geo.vt = vr - geo.vn * geo.n + geo.n.cross(wr);
        geo.dt = update_history ? dt : 0.0;  // setup: the springs as they are (LAMMPS: no shear update)
        ContactHistory h;
        if constexpr (hs > 0) {
          if (update_history) {
            h.shear = &list.history[p * hs];
          } else {
            for (int k = 0; k < hs; ++k) hist_scratch[k] = list.history[p * hs + k];
            h.shear = hist_scratch;
          }
        }
        const ContactResult res = law.evaluate(geo, h);
        if (update_history) {
          list.touching[p] = 1;
          list.sliding[p] = res.sliding;
          acc.diss_normal += res.diss_normal;
          acc.diss_tangential += res.diss_tangential;
          acc.diss_sliding += res.diss_sliding;
        }
        const Vec3 force = res.fn * geo.n + res.ft;
        const Vec3 tor = geo.n.cross(res.ft);
        fi_acc += force;
        ti_acc -= ri * tor;
        F[j] -= force;
        T[j] -= g.r[j] * tor;
        if constexpr (Record) {
          acc.elastic += res.elastic;
          ContactRecord& c = (*records)[p];
          c.i = static_cast<std::int32_t>(i);
          c.j = j;
          c.sx = list.sx[p];
          c.sy = list.sy[p];
          c.sliding = res.sliding;
          c.fn = res.fn;
          c.n = geo.n;
          c.ft = res.ft;
          c.overlap = geo.overlap;
          c.point = xi - (ri - 0.5 * geo.overlap) * geo.n;
          c.power_sliding = res.diss_sliding / dt;
          c.power_normal = res.diss_normal / dt;
          c.power_tangential = res.diss_tangential / dt;
        }
      }
      F[i] += fi_acc;
      T[i] += ti_acc;
    }
    buf.tally[tid] = acc;
    if (threads > 1) {
#pragma omp barrier
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        Vec3 fs = buf.f[0][i], ts = buf.t[0][i];
        for (int k = 1; k < threads; ++k) {
          fs += buf.f[k][i];
          ts += buf.t[k][i];
        }
        g.f[i] = fs;
        g.t[i] = ts;
      }
    }
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (!g.fixed[i]) g.f[i] += g.m[i] * grav;
  }
  double el = 0;
  for (int k = 0; k < threads; ++k) {  // fixed order: deterministic for a thread count
    tally.diss_normal += buf.tally[k].diss_normal;
    tally.diss_tangential += buf.tally[k].diss_tangential;
    tally.diss_sliding += buf.tally[k].diss_sliding;
    el += buf.tally[k].elastic;
  }
  if (Record && elastic) *elastic = el;
}

}  // namespace chute
