#pragma once
// The hot loop. Each thread owns a contiguous range of grains i (balanced by pair count) and
// makes two passes over its pairs:
//   A. touch test of every listed pair -> this step's touching pairs (a compact index, built
//      without a data-dependent branch); the history of pairs that have just separated is
//      cleared;
//   B. the contact law on the touching pairs, a pack of contacts per SIMD instruction (the
//      law parts are written once for one contact or a pack, see model/lanes.hpp), then each
//      lane's force and torque added to the thread's buffer in pair order.
// The buffers are summed in thread order, so results are deterministic for a thread count.
// Instantiated per law and per Record / Update flags, so unused parts and outputs are compiled
// away. Nothing allocates once the buffers have grown to the list's size.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/grains.hpp"
#include "engine/pair_list.hpp"
#include "engine/snapshot.hpp"
#include "model/contact_state.hpp"
#include "model/lanes.hpp"

namespace chute {

struct KernelTally {
  double diss_normal = 0, diss_tangential = 0, diss_sliding = 0, elastic = 0;
};

// One thread's working arrays (grown, never shrunk; aligned so threads never share a line).
struct alignas(64) ThreadScratch {
  std::vector<std::int32_t> pair, gi;  // touching pairs of this step and their grain i
  std::vector<Vec3> F, T;              // force / torque buffer over grains [lo, hi) (threads > 1)
  std::vector<ContactRecord> records;  // record steps only
  std::size_t begin = 0, end = 0;      // grains i of this thread
  std::size_t lo = 0, hi = 0;          // grains whose forces it touches
  KernelTally tally;

  std::size_t bytes() const {
    return (pair.capacity() + gi.capacity()) * 4 + (F.capacity() + T.capacity()) * sizeof(Vec3) +
           records.capacity() * sizeof(ContactRecord);
  }
};

struct ForceBuffers {
  std::vector<ThreadScratch> th;
  std::size_t bytes() const {
    std::size_t b = 0;
    for (const auto& t : th) b += t.bytes();
    return b;
  }
};

namespace detail {

// Splits the grains into `threads` contiguous ranges with about equal numbers of pairs.
inline void split_by_pairs(const PairList& list, std::size_t n, int threads, ForceBuffers& buf) {
  const std::int64_t np = static_cast<std::int64_t>(list.size());
  std::size_t prev = 0;
  for (int t = 0; t < threads; ++t) {
    std::size_t e = n;
    if (t + 1 < threads) {
      const std::int64_t target = np * (t + 1) / threads;
      e = static_cast<std::size_t>(std::lower_bound(list.start.begin(), list.start.begin() + n, target) -
                                   list.start.begin());
      e = std::max(prev, std::min(e, n));
    }
    buf.th[t].begin = prev;
    buf.th[t].end = e;
    prev = e;
  }
}

}  // namespace detail

// One thread's share of a force evaluation: phases A and B for its grains (S.begin..S.end),
// into g.f / g.t directly when it is the only thread (gravity m g included on flowing grains),
// into its own buffer otherwise (then force_sum). When Update, advances the history and the
// touching/sliding flags in `list` and leaves this step's dissipation in S.tally (otherwise, as
// at setup, springs are read as they are and nothing is written back); when Record, fills
// S.records with the thread's touching contacts in pair order. Call force_prepare first (once
// per list), and from inside a parallel region of `threads` threads.
// `preset`: with one thread, g.f / g.t already hold gravity and zero (the step loop's grain pass
// writes them once it has used the last forces), so the kernel need not clear them.
template <class L, bool Record, bool Update>
void force_thread(Grains& g, const Box& box, PairList& list, const L& law, const Vec3& grav, double dt,
                  int threads, ForceBuffers& buf, int tid, bool preset = false) {
  const std::size_t n = g.size();
  constexpr int hs = L::history_size;
  const double lx = box.lx, ly = box.ly;
  const double dtl = Update ? dt : 0.0;  // setup: springs as they are (LAMMPS: no shear update)
  const Vec3* X = g.x.data();
  const Vec3* V = g.v.data();
  const Vec3* W = g.w.data();
  const double* R = g.r.data();
  const double* M = g.m.data();
  const double* IM = g.inv_m.data();
  const std::uint8_t* FIX = g.fixed.data();
  const std::int32_t* START = list.start.data();
  const std::int32_t* J = list.j.data();
  const std::int8_t* SX = list.sx.data();
  const std::int8_t* SY = list.sy.data();
  double* HIST = list.history.data();
  std::uint8_t* TOUCH = list.touching.data();
  std::uint8_t* SLIDE = list.sliding.data();
  {
    ThreadScratch& S = buf.th[tid];
    const std::size_t i0 = S.begin, i1 = S.end;
    const std::size_t npairs = static_cast<std::size_t>(START[i1] - START[i0]);
    if (S.pair.size() < npairs) {
      S.pair.resize(npairs);
      S.gi.resize(npairs);
    }
    std::int32_t* PAIR = S.pair.data();
    std::int32_t* GI = S.gi.data();

    // ---- A: which listed pairs touch ----
    std::size_t nk = 0;
    for (std::size_t i = i0; i < i1; ++i) {
      const double xi = X[i].x(), yi = X[i].y(), zi = X[i].z(), ri = R[i];
      const std::int32_t pe = START[i + 1];
      for (std::int32_t p = START[i]; p < pe; ++p) {
        const std::int32_t j = J[p];
        const double dx = xi - X[j].x() - SX[p] * lx, dy = yi - X[j].y() - SY[p] * ly, dz = zi - X[j].z();
        const double rs = ri + R[j];
        const bool t = dx * dx + dy * dy + dz * dz < rs * rs;
        if constexpr (Update) {
          // Just separated: the spring is forgotten. (One branch on the combined condition,
          // which is rarely true; branching on TOUCH alone would be mispredicted.)
          if (static_cast<bool>(TOUCH[p] & !t)) {
            TOUCH[p] = 0;
            SLIDE[p] = 0;
            for (int k = 0; k < hs; ++k) HIST[static_cast<std::size_t>(p) * hs + k] = 0.0;
          }
        }
        PAIR[nk] = p;
        GI[nk] = static_cast<std::int32_t>(i);
        nk += t;
      }
    }

    // ---- the force buffer: gravity first (one thread), or zero (summed with gravity later)
    Vec3* F;
    Vec3* T;
    std::size_t off = 0;
    if (threads == 1) {
      F = g.f.data();
      T = g.t.data();
      if (!preset)
        for (std::size_t i = 0; i < n; ++i) {
          F[i] = FIX[i] ? Vec3::Zero() : Vec3(M[i] * grav);
          T[i] = Vec3::Zero();
        }
    } else {
      const std::size_t lo = S.lo, hi = S.hi;
      if (S.F.size() < hi - lo) {
        S.F.resize(hi - lo);
        S.T.resize(hi - lo);
      }
      F = S.F.data();
      T = S.T.data();
      off = lo;
      for (std::size_t i = 0; i < hi - lo; ++i) F[i] = T[i] = Vec3::Zero();
    }
    // Adds one contact's force (on i, opposite on j) and torques, in pair order.
    auto deposit = [&](std::size_t i, std::size_t j, const Vec3& force, const Vec3& tor) __attribute__((always_inline)) {
      F[i - off] += force;
      T[i - off] -= R[i] * tor;
      F[j - off] -= force;
      T[j - off] -= R[j] * tor;
    };

    // ---- B: the law on the touching pairs, a pack of contacts per SIMD instruction ----
    double dn = 0, dtg = 0, dsl = 0, el = 0;
    if constexpr (Record) S.records.clear();
    std::size_t k0 = 0;
    // Record steps run this same loop (only writing records besides), so recording a step
    // never changes its forces: output must not change the trajectory.
    if constexpr (Update) {
      constexpr std::size_t LANES = Pack::size();
      using V3 = Vec3T<Pack>;
      Pack an(0.0), at(0.0), as(0.0), ael(0.0);
      for (; k0 + LANES <= nk; k0 += LANES) {
        alignas(64) std::int32_t pi[LANES], ii[LANES], jj[LANES], i3[LANES], j3[LANES], p3[LANES];
        for (std::size_t l = 0; l < LANES; ++l) {
          pi[l] = PAIR[k0 + l];
          ii[l] = GI[k0 + l];
          jj[l] = J[pi[l]];
          i3[l] = 3 * ii[l];
          j3[l] = 3 * jj[l];
          p3[l] = hs * pi[l];
        }
        auto gather3 = [&](const Vec3* a, const std::int32_t* idx3) __attribute__((always_inline)) {
          const double* b = a->data();
          return V3(gather(b, idx3), gather(b + 1, idx3), gather(b + 2, idx3));
        };
        const Pack shx([&](auto l) { return SX[pi[l]] * lx; });
        const Pack shy([&](auto l) { return SY[pi[l]] * ly; });
        const V3 shift{shx, shy, Pack(0.0)};
        const V3 del = gather3(X, i3) - gather3(X, j3) - shift;
        const Pack ri = gather(R, ii), rj = gather(R, jj);
        const Pack r = lane_sqrt(del.squaredNorm());
        ContactGeometryT<V3> geo;
        geo.n = del * (1.0 / r);  // one division, not three
        geo.overlap = ri + rj - r;
        const Pack mi = gather(M, ii), mj = gather(M, jj);
        // Fixed grains are those with 1/m = 0.
        const Pack fi = gather(IM, ii), fj = gather(IM, jj);
        const Pack mm = mi * mj / (mi + mj);
        geo.meff = choose(fi == 0.0, mj, choose(fj == 0.0, mi, mm));
        const V3 vr = gather3(V, i3) - gather3(V, j3);
        geo.vn = vr.dot(geo.n);
        const V3 wr = ri * gather3(W, i3) + rj * gather3(W, j3);
        geo.vt = vr - geo.vn * geo.n + geo.n.cross(wr);
        geo.dt = dtl;
        V3 shear = V3::Zero();
        if constexpr (hs > 0)
          for (int c = 0; c < 3; ++c) shear[c] = gather(HIST + c, p3);
        const ContactResultT<V3> res = law.evaluate(geo, shear);
        const V3 force = res.fn * geo.n + res.ft;
        const V3 tor = geo.n.cross(res.ft);
        an += res.diss_normal;
        at += res.diss_tangential;
        as += res.diss_sliding;
        alignas(64) double fo[3][LANES], to[3][LANES], sh[3][LANES];
        for (int c = 0; c < 3; ++c) {
          force[c].copy_to(fo[c], stdx::vector_aligned);
          tor[c].copy_to(to[c], stdx::vector_aligned);
          if constexpr (hs > 0) shear[c].copy_to(sh[c], stdx::vector_aligned);
        }
        for (std::size_t l = 0; l < LANES; ++l) {
          const std::int32_t p = pi[l];
          if constexpr (hs > 0)
            for (int c = 0; c < 3; ++c) HIST[std::size_t(p) * hs + c] = sh[c][l];
          TOUCH[p] = 1;
          SLIDE[p] = res.sliding[l];
          deposit(std::size_t(ii[l]), std::size_t(jj[l]), Vec3(fo[0][l], fo[1][l], fo[2][l]),
                  Vec3(to[0][l], to[1][l], to[2][l]));
        }
        if constexpr (Record) {
          ael += res.elastic;
          alignas(64) double nv[3][LANES], fv[3][LANES], fnv[LANES], ov[LANES], pn[LANES], pt[LANES], ps[LANES];
          for (int c = 0; c < 3; ++c) {
            geo.n[c].copy_to(nv[c], stdx::vector_aligned);
            res.ft[c].copy_to(fv[c], stdx::vector_aligned);
          }
          res.fn.copy_to(fnv, stdx::vector_aligned);
          geo.overlap.copy_to(ov, stdx::vector_aligned);
          res.diss_normal.copy_to(pn, stdx::vector_aligned);
          res.diss_tangential.copy_to(pt, stdx::vector_aligned);
          res.diss_sliding.copy_to(ps, stdx::vector_aligned);
          for (std::size_t l = 0; l < LANES; ++l) {
            const std::int32_t p = pi[l], i = ii[l];
            ContactRecord c;
            c.i = i;
            c.j = jj[l];
            c.sx = SX[p];
            c.sy = SY[p];
            c.sliding = res.sliding[l];
            c.fn = fnv[l];
            c.n = Vec3(nv[0][l], nv[1][l], nv[2][l]);
            c.ft = Vec3(fv[0][l], fv[1][l], fv[2][l]);
            c.overlap = ov[l];
            c.point = X[i] - (R[i] - 0.5 * c.overlap) * c.n;
            c.power_sliding = ps[l] / dt;
            c.power_normal = pn[l] / dt;
            c.power_tangential = pt[l] / dt;
            S.records.push_back(c);
          }
        }
      }
      dn = stdx::reduce(an);
      dtg = stdx::reduce(at);
      dsl = stdx::reduce(as);
      if constexpr (Record) el = stdx::reduce(ael);
    }
    // One contact at a time: the remainder of the packs and setup evaluations.
    for (std::size_t k = k0; k < nk; ++k) {
      const std::int32_t p = PAIR[k];
      const std::int32_t i = GI[k];
      const std::int32_t j = J[p];
      const Vec3 del(X[i].x() - X[j].x() - SX[p] * lx, X[i].y() - X[j].y() - SY[p] * ly, X[i].z() - X[j].z());
      const double ri = R[i], rj = R[j];
      const double r = std::sqrt(del.squaredNorm());
      ContactGeometry geo;
      geo.n = del * (1.0 / r);  // as in the packed loop
      geo.overlap = ri + rj - r;
      const double mi = M[i], mj = M[j];
      const double mm = mi * mj / (mi + mj);
      geo.meff = FIX[i] ? mj : (FIX[j] ? mi : mm);
      const Vec3 vr = V[i] - V[j];
      geo.vn = vr.dot(geo.n);
      const Vec3 wr = ri * W[i] + rj * W[j];
      geo.vt = vr - geo.vn * geo.n + geo.n.cross(wr);
      geo.dt = dtl;
      Vec3 shear = Vec3::Zero();
      double* hp = HIST + static_cast<std::size_t>(p) * hs;
      if constexpr (hs > 0) shear = Vec3(hp[0], hp[1], hp[2]);
      const ContactResult res = law.evaluate(geo, shear);
      const Vec3 force = res.fn * geo.n + res.ft;
      const Vec3 tor = geo.n.cross(res.ft);
      if constexpr (Update) {
        if constexpr (hs > 0)
          for (int c = 0; c < 3; ++c) hp[c] = shear[c];
        TOUCH[p] = 1;
        SLIDE[p] = res.sliding;
        dn += res.diss_normal;
        dtg += res.diss_tangential;
        dsl += res.diss_sliding;
      }
      deposit(std::size_t(i), std::size_t(j), force, tor);
      if constexpr (Record) {
        el += res.elastic;
        ContactRecord c;
        c.i = i;
        c.j = j;
        c.sx = SX[p];
        c.sy = SY[p];
        c.sliding = res.sliding;
        c.fn = res.fn;
        c.n = geo.n;
        c.ft = res.ft;
        c.overlap = geo.overlap;
        c.point = X[i] - (ri - 0.5 * geo.overlap) * geo.n;
        c.power_sliding = res.diss_sliding / dt;
        c.power_normal = res.diss_normal / dt;
        c.power_tangential = res.diss_tangential / dt;
        S.records.push_back(c);
      }
    }
    S.tally = KernelTally{dn, dtg, dsl, el};

  }
}

// Sizes the per-thread buffers, splits the grains among threads and finds the range of grains
// each thread's pairs touch (its force buffer), once per list rather than at every step.
inline void force_prepare(const Grains& g, const PairList& list, int threads, ForceBuffers& buf) {
  if (static_cast<int>(buf.th.size()) < threads) buf.th.resize(threads);
  detail::split_by_pairs(list, g.size(), threads, buf);
  for (int t = 0; t < threads; ++t) {
    ThreadScratch& S = buf.th[t];
    std::size_t lo = S.begin, hi = S.end;
    for (auto p = list.start[S.begin]; p < list.start[S.end]; ++p) {
      lo = std::min(lo, static_cast<std::size_t>(list.j[p]));
      hi = std::max(hi, static_cast<std::size_t>(list.j[p]) + 1);
    }
    S.lo = lo;
    S.hi = hi;
  }
}

// With several threads: grain i's force and torque, summed over the thread buffers in thread
// order (deterministic), gravity first. Call after every thread's force_thread is done.
inline void force_sum(Grains& g, const Vec3& grav, int threads, const ForceBuffers& buf, std::size_t i) {
  Vec3 fs = g.fixed[i] ? Vec3::Zero() : Vec3(g.m[i] * grav), ts = Vec3::Zero();
  for (int t = 0; t < threads; ++t) {
    const ThreadScratch& B = buf.th[t];
    if (i >= B.lo && i < B.hi) {
      fs += B.F[i - B.lo];
      ts += B.T[i - B.lo];
    }
  }
  g.f[i] = fs;
  g.t[i] = ts;
}

// Adds the threads' dissipation of one evaluation to `tally`, in thread order.
inline double force_tallies(int threads, const ForceBuffers& buf, EnergyTally& tally) {
  double e = 0;
  for (int t = 0; t < threads; ++t) {
    tally.diss_normal += buf.th[t].tally.diss_normal;
    tally.diss_tangential += buf.th[t].tally.diss_tangential;
    tally.diss_sliding += buf.th[t].tally.diss_sliding;
    e += buf.th[t].tally.elastic;
  }
  return e;
}

// A whole force evaluation in its own parallel region (setup steps, record steps, tests).
template <class L, bool Record, bool Update>
void compute_forces_impl(Grains& g, const Box& box, PairList& list, const L& law, const Vec3& grav,
                         double dt, int threads, ForceBuffers& buf, EnergyTally& tally, double* elastic,
                         std::vector<ContactRecord>* records) {
  force_prepare(g, list, threads, buf);
#pragma omp parallel num_threads(threads)
  {
    force_thread<L, Record, Update>(g, box, list, law, grav, dt, threads, buf, omp_get_thread_num());
    if (threads > 1) {
#pragma omp barrier
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < g.size(); ++i) force_sum(g, grav, threads, buf, i);
    }
  }
  const double e = force_tallies(threads, buf, tally);
  if constexpr (Record) {
    records->clear();
    for (int t = 0; t < threads; ++t)
      records->insert(records->end(), buf.th[t].records.begin(), buf.th[t].records.end());
    if (elastic) *elastic = e;
  }
}

// The entry point: update_history false evaluates as at a setup step (nothing written back).
template <class L, bool Record>
void compute_forces(Grains& g, const Box& box, PairList& list, const L& law, const Vec3& grav, double dt,
                    int threads, bool update_history, ForceBuffers& buf, EnergyTally& tally, double* elastic,
                    std::vector<ContactRecord>* records) {
  if (update_history)
    compute_forces_impl<L, Record, true>(g, box, list, law, grav, dt, threads, buf, tally, elastic, records);
  else
    compute_forces_impl<L, Record, false>(g, box, list, law, grav, dt, threads, buf, tally, elastic, records);
}

}  // namespace chute
