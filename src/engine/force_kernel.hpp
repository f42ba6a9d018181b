#pragma once
// The hot loop. Each thread owns a contiguous range of grains i (balanced by an estimate of
// their cost: grains, listed pairs, touching pairs) and makes two passes over its pairs:
//   A. touch test of every listed pair -> this step's touching pairs (a compact index, built
//      without a data-dependent branch, engine/touch_test.hpp); the history of pairs that have
//      just separated is cleared;
//   B. the contact law on the touching pairs, a pack of contacts per SIMD instruction (the
//      law parts are written once for one contact or a pack, see model/lanes.hpp), then each
//      lane's force and torque added in pair order.
// A thread adds forces straight into g.f / g.t for the grains it owns. Pairs are stored once
// (j > i) and grains are sorted by cell with z slowest, so its pairs reach past its range only
// into a thin layer of the next thread's grains (its halo): those go to a small buffer, which
// the owner adds after the threads meet, in thread order. Results are deterministic for a
// thread count. Instantiated per law and per Record / Update flags, so unused parts and outputs
// are compiled away. Nothing allocates once the buffers have grown to the list's size.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/grains.hpp"
#include "engine/pair_list.hpp"
#include "engine/snapshot.hpp"
#include "engine/touch_test.hpp"
#include "model/contact_state.hpp"
#include "model/lanes.hpp"

namespace chute {

// The four sums of an evaluation, for one contact at a time (double) or a pack of them: energy
// dissipated by normal damping, tangential damping and Coulomb sliding, and (record steps) the
// elastic energy in the springs. The same names as ContactResultT's and EnergyTally's.
template <class T>
struct TallyT {
  T diss_normal = T(0.0), diss_tangential = T(0.0), diss_sliding = T(0.0), elastic = T(0.0);
};
using KernelTally = TallyT<double>;

// One thread's working arrays (grown, never shrunk; aligned so threads never share a line).
struct alignas(64) ThreadScratch {
  std::vector<std::int32_t> pair, gi;  // touching pairs of this step and their grain i
  std::vector<Vec3> F, T;              // force / torque on the halo, grains [end, hi)
  std::vector<ContactRecord> records;  // record steps only
  std::size_t begin = 0, end = 0;      // grains i of this thread (it owns their forces)
  std::size_t shared = 0;              // [begin, shared): grains in a lower thread's halo
  std::size_t upper = 0;               // [upper, end): the rows whose pairs reach its own halo
  std::size_t hi = 0;                  // its pairs reach grains below hi (>= end)
  KernelTally tally;

  std::size_t bytes() const {
    return (pair.capacity() + gi.capacity()) * 4 + (F.capacity() + T.capacity()) * sizeof(Vec3) +
           records.capacity() * sizeof(ContactRecord);
  }
};

struct ForceBuffers {
  std::vector<ThreadScratch> th;
  std::vector<std::int32_t> row;   // grain i of each listed pair (the flat touch test's input)
  std::vector<std::int64_t> cost;  // prefix sums of the grains' cost estimates (threads > 1)
  std::vector<std::int32_t> reach; // [i + 1]: how far rows 0..i reach (one past their highest j; threads > 1)
  std::size_t bytes() const {
    std::size_t b = (row.capacity() + 2 * cost.capacity() + reach.capacity()) * 4;
    for (const auto& t : th) b += t.bytes();
    return b;
  }
};

// Relative costs per step that balance the threads: a listed pair's touch test, a touching
// pair's law, a flowing grain's update (a frozen one's is nearly free). Measured per thread on
// the bench workloads (docs/performance.md); only the split uses them, so they change speed,
// never results beyond round-off.
struct SplitWeights {
  static constexpr std::int64_t pair = 2, touching = 12, flowing = 4, frozen = 1;
  // The extra cost of each grain of a halo (grains [e, reach) of a split at e), on the thread
  // below, which reads those grains after their owner moved them, and on the thread above,
  // which adds the halo forces and moves them after the one below read them: cache lines that
  // change core every step (on the 2-core Zen 5 of docs/performance.md thread 1's halo share of
  // the update costs ~20 ns per grain against ~5 for one of its own grains). Chosen by
  // measurement: 2 / 10 against 0 / 0 and 10 / 10, the busier thread's CPU time per step 2-3 %
  // lower on both paper workloads.
  static constexpr std::int64_t halo_below = 2, halo_above = 10;
};

namespace detail {

// Estimated cost of grain i's share of a step: its update, its listed pairs and those of its
// pairs that touch at the positions `xr`.
inline std::int64_t grain_cost(const Grains& g, const PairList& list, const Vec3* xr, double lx, double ly,
                               std::size_t i) {
  std::int64_t touching = 0;
  for (auto p = list.start[i]; p < list.start[i + 1]; ++p) {
    const std::int32_t j = list.j[p];
    const Vec3 d = xr[i] - xr[j] - Vec3(list.sx[p] * lx, list.sy[p] * ly, 0.0);
    const double rs = g.r[i] + g.r[j];
    touching += d.squaredNorm() < rs * rs;
  }
  return (g.fixed[i] ? SplitWeights::frozen : SplitWeights::flowing) +
         SplitWeights::pair * (list.start[i + 1] - list.start[i]) + SplitWeights::touching * touching;
}

// Splits grains [0, n) into `threads` contiguous ranges of about equal cost, given each grain's
// cost in cost[1..n] and how far each row reaches in reach[1..n]; leaves the prefix sums in cost
// and the prefix maxima in reach. A split at e makes a halo, grains [e, reach[e]), whose cost
// (SplitWeights::halo_*) falls on both threads beside it; its size depends on where in a cell
// layer e falls (a split at a layer's start: one layer; inside a layer: the rest of it and
// most of the next, through the periodic y wrap). So each split is chosen, near the point that
// balances the grains' costs alone, where the larger of the thread's cost and the mean cost of
// the threads above (halo costs included) is least.
inline void split_by_cost(std::size_t n, int threads, ForceBuffers& buf) {
  buf.cost[0] = 0;
  buf.reach[0] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    buf.cost[i + 1] += buf.cost[i];
    buf.reach[i + 1] = std::max(buf.reach[i + 1], buf.reach[i]);
  }
  const std::int64_t* C = buf.cost.data();
  const std::int64_t lo_w = SplitWeights::halo_below, up_w = SplitWeights::halo_above;
  // The halo of a split at e (the grains above e that rows below e reach).
  auto halo = [&](std::size_t e) {
    return static_cast<std::int64_t>(std::min(n, std::max(e, static_cast<std::size_t>(buf.reach[e]))) - e);
  };
  std::size_t prev = 0;
  std::int64_t below = 0;  // the halo cost thread t carries from the split below it
  for (int t = 0; t < threads; ++t) {
    std::size_t e = n;
    if (t + 1 < threads) {
      const int above = threads - t - 1;
      const std::int64_t target = C[prev] + (C[n] - C[prev]) / (above + 1);
      const std::size_t mid = std::max(
          prev, static_cast<std::size_t>(std::lower_bound(C + prev, C + n + 1, target) - C));
      // Weighted by the thread counts, so that the comparison stays in integers. The splits
      // still to come are counted with the halo of the plain split here.
      const std::int64_t later = (above - 1) * (lo_w + up_w) * halo(mid);
      auto worst = [&](std::size_t e2) {
        const std::int64_t h = halo(e2);
        const std::int64_t own = C[e2] - C[prev] + below + lo_w * h;
        const std::int64_t rest = C[n] - C[e2] + up_w * h + later;
        return std::max(own * above, rest);
      };
      // (No empty range while there are grains to share.)
      const std::size_t w = static_cast<std::size_t>(2 * halo(mid)) + 64;
      const std::size_t first = std::min(mid, prev + 1);
      const std::size_t a = mid > first + w ? mid - w : first, b = std::min(n, mid + w);
      e = mid;
      std::int64_t best = worst(mid);
      for (std::size_t k = a; k <= b; ++k) {
        const std::int64_t v = worst(k);
        if (v < best) {
          best = v;
          e = k;
        }
      }
      below = up_w * std::min<std::int64_t>(halo(e), static_cast<std::int64_t>(n - e));
    }
    buf.th[t].begin = prev;
    buf.th[t].end = e;
    prev = e;
  }
}

}  // namespace detail

// The geometry of a contact (i, j) seen from i, for one contact (Vec3) or a pack (Vec3T<Pack>):
// the same arithmetic either way. Fixed grains are those with 1/m = 0.
template <class V3, class T = scalar_of<V3>>
CHUTE_INLINE ContactGeometryT<V3> contact_geometry(const V3& xi, const V3& xj, const V3& shift, T ri, T rj, T mi,
                                                   T mj, T inv_mi, T inv_mj, const V3& vi, const V3& vj,
                                                   const V3& wi, const V3& wj, double dt) {
  ContactGeometryT<V3> geo;
  const V3 del = xi - xj - shift;
  const T r = lane_sqrt(del.squaredNorm());
  geo.n = del * (1.0 / r);  // one division, not three
  geo.overlap = ri + rj - r;
  const T mm = mi * mj / (mi + mj);
  geo.meff = choose(inv_mi == 0.0, mj, choose(inv_mj == 0.0, mi, mm));
  const V3 vr = vi - vj;
  geo.vn = vr.dot(geo.n);
  const V3 wr = ri * wi + rj * wj;
  geo.vt = vr - geo.vn * geo.n + geo.n.cross(wr);
  geo.dt = dt;
  return geo;
}

// One touching contact as observers get it (both paths, lane by lane for packs).
CHUTE_INLINE ContactRecord contact_record(std::int32_t i, std::int32_t j, std::int8_t sx, std::int8_t sy,
                                          bool sliding, double fn, const Vec3& n, const Vec3& ft, double overlap,
                                          const Vec3& xi, double ri, const TallyT<double>& diss, double dt) {
  ContactRecord c;
  c.i = i;
  c.j = j;
  c.sx = sx;
  c.sy = sy;
  c.sliding = sliding;
  c.fn = fn;
  c.n = n;
  c.ft = ft;
  c.overlap = overlap;
  c.point = xi - (ri - 0.5 * overlap) * n;
  c.power_sliding = diss.diss_sliding / dt;
  c.power_normal = diss.diss_normal / dt;
  c.power_tangential = diss.diss_tangential / dt;
  return c;
}

// One thread's share of a force evaluation: phases A and B for its grains (S.begin..S.end),
// into g.f / g.t for the grains it owns (gravity m g included on flowing grains) and into its
// halo buffer for the grains above (then force_halo_add, after every thread is done). When
// Update, advances the history and the touching/sliding flags in `list` and leaves this step's
// dissipation in S.tally (otherwise, as at setup, springs are read as they are and nothing is
// written back); when Record, fills S.records with the thread's touching contacts (the rows
// reaching the halo first, each in pair order). Call force_prepare first (once per list), and
// from inside a parallel region with one thread per split range.
// `preset`: g.f / g.t of the thread's grains already hold gravity and zero (the step loop's
// grain pass writes them once it has used the last forces), so the kernel need not clear them.
// `halo_done()` is called once the halo buffer is written and no halo grain will be read again.
struct NoSignal {
  void operator()() const {}
};

namespace detail {

// The arrays one thread's evaluation reads and writes, and its passes over pairs. (Its
// methods are inlined into force_thread: out of line, the loads through `this` cost.)
template <class L, bool Record, bool Update>
struct ForcePass {
  static constexpr int hs = L::history_size;
  const L& law;
  ThreadScratch& S;
  const Vec3 *X, *V, *W;
  const double *R, *M, *IM;
  const std::int32_t* J;
  const std::int8_t *SX, *SY;
  double* HIST;
  std::uint8_t *TOUCH, *SLIDE;
  Vec3 *F, *T, *HF, *HT;  // own grains' forces and torques; the halo's, grains [i1, hi)
  std::int32_t *PAIR, *GI;
  std::size_t i1;
  double lx, ly, dt, dtl;  // dtl: the springs' time step (0 at setup: LAMMPS's no shear update)
  TouchInput tin;
  TouchHistory th;
  KernelTally sum;

  // Adds one contact's force (on i, opposite on j) and torques, in pair order. (i is always
  // the thread's own grain; j > i is its own or in its halo.)
  CHUTE_INLINE void deposit(std::size_t i, std::size_t j, const Vec3& force, const Vec3& tor) {
    F[i] += force;
    T[i] -= R[i] * tor;
    const bool own = j < i1;
    Vec3& fj = own ? F[j] : HF[j - i1];
    Vec3& tj = own ? T[j] : HT[j - i1];
    fj -= force;
    tj -= R[j] * tor;
  }

  // The packs of touching contacts [k0, nk): returns where the single contacts begin. Record
  // steps run this same loop (only writing records besides), so recording a step never changes
  // its forces: output must not change the trajectory.
  CHUTE_INLINE std::size_t packs(std::size_t nk) {
    constexpr std::size_t LANES = Pack::size();
    using V3 = Vec3T<Pack>;
    TallyT<Pack> ps;
    std::size_t k0 = 0;
    for (; k0 + LANES <= nk; k0 += LANES) {
      alignas(64) std::int32_t pi[LANES], ii[LANES], jj[LANES], p3[LANES];
      for (std::size_t l = 0; l < LANES; ++l) {
        pi[l] = PAIR[k0 + l];
        ii[l] = GI[k0 + l];
        jj[l] = J[pi[l]];
        p3[l] = hs * pi[l];
      }
      // The 3-vectors by loads and a transposition (lanes.hpp), the scalars by gathers.
      auto xyz = [&](const Vec3* a, const std::int32_t* idx) __attribute__((always_inline)) {
        return gather_xyz(a->data(), idx);
      };
      const Pack shx([&](auto l) { return SX[pi[l]] * lx; });
      const Pack shy([&](auto l) { return SY[pi[l]] * ly; });
      const Pack ri = gather(R, ii), rj = gather(R, jj);
      const ContactGeometryT<V3> geo =
          contact_geometry(xyz(X, ii), xyz(X, jj), V3{shx, shy, Pack(0.0)}, ri, rj, gather(M, ii), gather(M, jj),
                           gather(IM, ii), gather(IM, jj), xyz(V, ii), xyz(V, jj), xyz(W, ii), xyz(W, jj), dtl);
      V3 shear = V3::Zero();
      if constexpr (hs == 3)
        shear = gather_xyz(HIST, pi);
      else if constexpr (hs > 0)
        for (int c = 0; c < 3; ++c) shear[c] = gather(HIST + c, p3);
      const ContactResultT<V3> res = law.evaluate(geo, shear);
      const V3 force = res.fn * geo.n + res.ft;
      const V3 tor = geo.n.cross(res.ft);
      ps.diss_normal += res.diss_normal;
      ps.diss_tangential += res.diss_tangential;
      ps.diss_sliding += res.diss_sliding;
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
        ps.elastic += res.elastic;
        alignas(64) double nv[3][LANES], fv[3][LANES], fnv[LANES], ov[LANES], pn[LANES], pt[LANES], psl[LANES];
        for (int c = 0; c < 3; ++c) {
          geo.n[c].copy_to(nv[c], stdx::vector_aligned);
          res.ft[c].copy_to(fv[c], stdx::vector_aligned);
        }
        res.fn.copy_to(fnv, stdx::vector_aligned);
        geo.overlap.copy_to(ov, stdx::vector_aligned);
        res.diss_normal.copy_to(pn, stdx::vector_aligned);
        res.diss_tangential.copy_to(pt, stdx::vector_aligned);
        res.diss_sliding.copy_to(psl, stdx::vector_aligned);
        for (std::size_t l = 0; l < LANES; ++l) {
          const std::int32_t p = pi[l], i = ii[l];
          S.records.push_back(contact_record(i, jj[l], SX[p], SY[p], res.sliding[l], fnv[l],
                                             Vec3(nv[0][l], nv[1][l], nv[2][l]), Vec3(fv[0][l], fv[1][l], fv[2][l]),
                                             ov[l], X[i], R[i], KernelTally{pn[l], pt[l], psl[l], 0.0}, dt));
        }
      }
    }
    sum.diss_normal += stdx::reduce(ps.diss_normal);
    sum.diss_tangential += stdx::reduce(ps.diss_tangential);
    sum.diss_sliding += stdx::reduce(ps.diss_sliding);
    if constexpr (Record) sum.elastic += stdx::reduce(ps.elastic);
    return k0;
  }

  // Touching contacts [k0, nk) one at a time: the remainder of the packs, and setup evaluations.
  CHUTE_INLINE void singles(std::size_t k0, std::size_t nk) {
    for (std::size_t k = k0; k < nk; ++k) {
      const std::int32_t p = PAIR[k];
      const std::int32_t i = GI[k];
      const std::int32_t j = J[p];
      const double ri = R[i], rj = R[j];
      const ContactGeometry geo = contact_geometry(X[i], X[j], Vec3(SX[p] * lx, SY[p] * ly, 0.0), ri, rj, M[i], M[j],
                                                   IM[i], IM[j], V[i], V[j], W[i], W[j], dtl);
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
        sum.diss_normal += res.diss_normal;
        sum.diss_tangential += res.diss_tangential;
        sum.diss_sliding += res.diss_sliding;
      }
      deposit(std::size_t(i), std::size_t(j), force, tor);
      if constexpr (Record) {
        sum.elastic += res.elastic;
        S.records.push_back(contact_record(i, j, SX[p], SY[p], res.sliding, res.fn, geo.n, res.ft, geo.overlap, X[i],
                                           ri, KernelTally{res.diss_normal, res.diss_tangential, res.diss_sliding, 0.0},
                                           dt));
      }
    }
  }

  // Passes A and B over the pairs of rows (grains i) [ra, rb).
  CHUTE_INLINE void rows(const std::int32_t* START, std::size_t ra, std::size_t rb) {
    // ---- A: which listed pairs touch ----
    const std::size_t nk = touching_pairs<Update>(tin, th, START[ra], START[rb], PAIR, GI);
    // ---- B: the law on the touching pairs, a pack of contacts per SIMD instruction ----
    std::size_t k0 = 0;
    if constexpr (Update) k0 = packs(nk);
    singles(k0, nk);
  }
};

}  // namespace detail

template <class L, bool Record, bool Update, class Signal = NoSignal>
void force_thread(Grains& g, const Box& box, PairList& list, const L& law, const Vec3& grav, double dt,
                  ForceBuffers& buf, int tid, bool preset = false, Signal&& halo_done = {}) {
  ThreadScratch& S = buf.th[tid];
  const std::size_t i0 = S.begin, i1 = S.end;
  const std::int32_t* START = list.start.data();
  const std::size_t npairs = static_cast<std::size_t>(START[i1] - START[i0]);  // (the most rows() sees)
  if (S.pair.size() < npairs + 8) {
    S.pair.resize(npairs + 8);
    S.gi.resize(npairs + 8);
  }
  // ---- the force buffers: gravity first on the own grains, zero on the halo
  Vec3* F = g.f.data();
  Vec3* T = g.t.data();
  const double* M = g.m.data();
  const std::uint8_t* FIX = g.fixed.data();
  if (!preset)
    for (std::size_t i = i0; i < i1; ++i) {
      F[i] = FIX[i] ? Vec3::Zero() : Vec3(M[i] * grav);
      T[i] = Vec3::Zero();
    }
  const std::size_t nh = S.hi - i1;
  if (S.F.size() < nh) {
    S.F.resize(nh);
    S.T.resize(nh);
  }
  for (std::size_t k = 0; k < nh; ++k) S.F[k] = S.T[k] = Vec3::Zero();
  if constexpr (Record) S.records.clear();
  using Pass = detail::ForcePass<L, Record, Update>;
  Pass pass{law, S, g.x.data(), g.v.data(), g.w.data(), g.r.data(), M, g.inv_m.data(), list.j.data(),
            list.sx.data(), list.sy.data(), list.history.data(), list.touching.data(), list.sliding.data(), F, T,
            S.F.data(), S.T.data(), S.pair.data(), S.gi.data(), i1, box.lx, box.ly, dt, Update ? dt : 0.0,
            TouchInput{g.x.data(), g.r.data(), buf.row.data(), list.j.data(), list.sx.data(), list.sy.data(),
                       box.lx, box.ly},
            TouchHistory{list.touching.data(), list.sliding.data(), list.history.data(), Pass::hs}, KernelTally{}};
  // The rows whose pairs reach the halo first: then `halo_done` says that the thread has
  // written its halo forces and reads no grain of the halo any more.
  pass.rows(START, S.upper, i1);
  halo_done();
  pass.rows(START, i0, S.upper);
  S.tally = pass.sum;
}

// force_prepare's phases, so that a running team (the step loop's) can run them between two
// meetings: sizing (one thread), rows and costs (every thread a range of grains), the split (one
// thread), each thread's reach (its own), the grains each shares with a lower thread's halo.
inline void prepare_size(const Grains& g, const PairList& list, int threads, ForceBuffers& buf) {
  if (static_cast<int>(buf.th.size()) < threads) buf.th.resize(threads);
  buf.row.resize(list.size());
  buf.cost.resize(g.size() + 1);
  buf.reach.resize(g.size() + 1);
}
// Grains [n t / T, n (t + 1) / T): their pairs' grain i, and (threads > 1) their cost estimates
// (the same whatever thread computes them).
inline void prepare_rows(int tid, int threads, const Grains& g, const PairList& list, const Box& box,
                         ForceBuffers& buf, const Vec3* x) {
  const std::size_t n = g.size();
  for (std::size_t i = n * tid / threads; i < n * (tid + 1) / threads; ++i) {
    std::int32_t far = 0;
    for (auto p = list.start[i]; p < list.start[i + 1]; ++p) {
      buf.row[p] = static_cast<std::int32_t>(i);
      far = std::max(far, list.j[p] + 1);
    }
    if (threads > 1) {
      buf.cost[i + 1] = detail::grain_cost(g, list, x, box.lx, box.ly, i);
      buf.reach[i + 1] = far;
    }
  }
}
inline void prepare_split(std::size_t n, int threads, ForceBuffers& buf) {
  if (threads > 1) {
    detail::split_by_cost(n, threads, buf);
  } else {
    buf.th[0].begin = 0;
    buf.th[0].end = n;
  }
}
// How far thread t's pairs reach (its halo [end, hi)) and its first row reaching there.
inline void prepare_reach(int tid, const PairList& list, ForceBuffers& buf) {
  ThreadScratch& S = buf.th[tid];
  S.hi = S.upper = S.end;
  for (std::size_t i = S.begin; i < S.end; ++i)
    for (auto p = list.start[i]; p < list.start[i + 1]; ++p) {
      const auto j = static_cast<std::size_t>(list.j[p]);
      if (j >= S.end && S.upper == S.end) S.upper = i;  // the first row reaching the halo
      S.hi = std::max(S.hi, j + 1);
    }
}
// [begin, shared): thread t's grains in a lower thread's halo (once every reach is known).
inline void prepare_shared(int tid, ForceBuffers& buf) {
  std::size_t reach = 0;  // the highest halo end of the threads below
  for (int u = 0; u < tid; ++u) reach = std::max(reach, buf.th[u].hi);
  ThreadScratch& S = buf.th[tid];
  S.shared = std::min(S.end, std::max(S.begin, reach));
}

// Sizes the per-thread buffers, splits the grains among threads (estimating which pairs touch
// from the positions `xr`, g.x when null), lists each pair's grain i and finds how far each
// thread's pairs reach (its halo), once per list rather than at every step. The step loop
// passes the positions of the last build, so that its split depends on the list alone: the
// same however the steps are split into calls, and after a restart.
inline void force_prepare(const Grains& g, const PairList& list, const Box& box, int threads, ForceBuffers& buf,
                          const Vec3* xr = nullptr) {
  prepare_size(g, list, threads, buf);
  const Vec3* x = xr ? xr : g.x.data();
#pragma omp parallel num_threads(threads)
  prepare_rows(omp_get_thread_num(), threads, g, list, box, buf, x);
  prepare_split(g.size(), threads, buf);
  for (int t = 0; t < threads; ++t) prepare_reach(t, list, buf);
  for (int t = 0; t < threads; ++t) prepare_shared(t, buf);
}

// With several threads, after every thread's force_thread: adds to grains [b, e) the halo
// forces of every thread whose halo they are in, in thread order (deterministic).
inline void force_halo_add(Grains& g, int threads, const ForceBuffers& buf, std::size_t b, std::size_t e) {
  for (int u = 0; u < threads; ++u) {
    const ThreadScratch& H = buf.th[u];
    const std::size_t lo = std::max(b, H.end), hi = std::min(e, H.hi);
    for (std::size_t i = lo; i < hi; ++i) {
      g.f[i] += H.F[i - H.end];
      g.t[i] += H.T[i - H.end];
    }
  }
}

// Adds one thread's dissipation of one evaluation to `tally`.
inline void add_dissipation(EnergyTally& tally, const KernelTally& k) {
  tally.diss_normal += k.diss_normal;
  tally.diss_tangential += k.diss_tangential;
  tally.diss_sliding += k.diss_sliding;
}
// Adds the threads' dissipation of one evaluation to `tally`, in thread order; returns their
// elastic energy.
inline double force_tallies(int threads, const ForceBuffers& buf, EnergyTally& tally) {
  double e = 0;
  for (int t = 0; t < threads; ++t) {
    add_dissipation(tally, buf.th[t].tally);
    e += buf.th[t].tally.elastic;
  }
  return e;
}

// A whole force evaluation in its own parallel region (setup steps, record steps, tests).
template <class L, bool Record, bool Update>
void compute_forces_impl(Grains& g, const Box& box, PairList& list, const L& law, const Vec3& grav,
                         double dt, int threads, ForceBuffers& buf, EnergyTally& tally, double* elastic,
                         std::vector<ContactRecord>* records, bool prepare) {
  if (prepare) force_prepare(g, list, box, threads, buf);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    force_thread<L, Record, Update>(g, box, list, law, grav, dt, buf, t);
    if (threads > 1) {
#pragma omp barrier
      force_halo_add(g, threads, buf, buf.th[t].begin, buf.th[t].end);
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
// `prepare` false: buf is already prepared for this list (the step loop's split, so that a
// record step adds its forces in exactly the order of a plain step).
template <class L, bool Record>
void compute_forces(Grains& g, const Box& box, PairList& list, const L& law, const Vec3& grav, double dt,
                    int threads, bool update_history, ForceBuffers& buf, EnergyTally& tally, double* elastic,
                    std::vector<ContactRecord>* records, bool prepare = true) {
  if (update_history)
    compute_forces_impl<L, Record, true>(g, box, list, law, grav, dt, threads, buf, tally, elastic, records, prepare);
  else
    compute_forces_impl<L, Record, false>(g, box, list, law, grav, dt, threads, buf, tally, elastic, records, prepare);
}

}  // namespace chute
