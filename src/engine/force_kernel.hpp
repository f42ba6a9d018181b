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

struct KernelTally {
  double diss_normal = 0, diss_tangential = 0, diss_sliding = 0, elastic = 0;
};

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
  std::size_t bytes() const {
    std::size_t b = (row.capacity() + 2 * cost.capacity()) * 4;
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
// cost in cost[1..n]; leaves the prefix sums in cost.
inline void split_by_cost(std::size_t n, int threads, ForceBuffers& buf) {
  buf.cost[0] = 0;
  for (std::size_t i = 0; i < n; ++i) buf.cost[i + 1] += buf.cost[i];
  std::size_t prev = 0;
  for (int t = 0; t < threads; ++t) {
    std::size_t e = n;
    if (t + 1 < threads) {
      const std::int64_t target = buf.cost[n] * (t + 1) / threads;
      e = static_cast<std::size_t>(std::lower_bound(buf.cost.begin(), buf.cost.begin() + n + 1, target) -
                                   buf.cost.begin());
      e = std::max(prev, std::min(e, n));
    }
    buf.th[t].begin = prev;
    buf.th[t].end = e;
    prev = e;
  }
}

}  // namespace detail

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

template <class L, bool Record, bool Update, class Signal = NoSignal>
void force_thread(Grains& g, const Box& box, PairList& list, const L& law, const Vec3& grav, double dt,
                  ForceBuffers& buf, int tid, bool preset = false, Signal&& halo_done = {}) {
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
    const std::size_t npairs = static_cast<std::size_t>(START[i1] - START[i0]);  // (the most rows() sees)
    if (S.pair.size() < npairs + 8) {
      S.pair.resize(npairs + 8);
      S.gi.resize(npairs + 8);
    }
    std::int32_t* PAIR = S.pair.data();
    std::int32_t* GI = S.gi.data();

    // ---- the force buffers: gravity first on the own grains, zero on the halo
    Vec3* F = g.f.data();
    Vec3* T = g.t.data();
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
    Vec3* HF = S.F.data();
    Vec3* HT = S.T.data();
    for (std::size_t k = 0; k < nh; ++k) HF[k] = HT[k] = Vec3::Zero();
    // Adds one contact's force (on i, opposite on j) and torques, in pair order.
    // (i is always the thread's own grain; j > i is its own or in its halo.)
    auto deposit = [&](std::size_t i, std::size_t j, const Vec3& force, const Vec3& tor) __attribute__((always_inline)) {
      F[i] += force;
      T[i] -= R[i] * tor;
      const bool own = j < i1;
      Vec3& fj = own ? F[j] : HF[j - i1];
      Vec3& tj = own ? T[j] : HT[j - i1];
      fj -= force;
      tj -= R[j] * tor;
    };

    double dn = 0, dtg = 0, dsl = 0, el = 0;
    if constexpr (Record) S.records.clear();
    const TouchInput tin{X, R, buf.row.data(), J, SX, SY, lx, ly};
    const TouchHistory th{TOUCH, SLIDE, HIST, hs};
    // Passes A and B over the pairs of rows (grains i) [ra, rb). (Inlined at both calls: out of
    // line, the captures by reference cost 7 % of a 1-thread step, measured.)
    auto rows = [&](std::size_t ra, std::size_t rb) __attribute__((always_inline)) {
      // ---- A: which listed pairs touch ----
      const std::size_t nk = touching_pairs<Update>(tin, th, START[ra], START[rb], PAIR, GI);
      // ---- B: the law on the touching pairs, a pack of contacts per SIMD instruction ----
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
        dn += stdx::reduce(an);
        dtg += stdx::reduce(at);
        dsl += stdx::reduce(as);
        if constexpr (Record) el += stdx::reduce(ael);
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
    };
    // The rows whose pairs reach the halo first: then `halo_done` says that the thread has
    // written its halo forces and reads no grain of the halo any more.
    rows(S.upper, i1);
    halo_done();
    rows(i0, S.upper);
    S.tally = KernelTally{dn, dtg, dsl, el};

  }
}

// Sizes the per-thread buffers, splits the grains among threads (estimating which pairs touch
// from the positions `xr`, g.x when null), lists each pair's grain i and finds how far each
// thread's pairs reach (its halo), once per list rather than at every step. The step loop
// passes the positions of the last build, so that its split depends on the list alone: the
// same however the steps are split into calls, and after a restart.
inline void force_prepare(const Grains& g, const PairList& list, const Box& box, int threads, ForceBuffers& buf,
                          const Vec3* xr = nullptr) {
  const std::size_t n = g.size();
  if (static_cast<int>(buf.th.size()) < threads) buf.th.resize(threads);
  buf.row.resize(list.size());
  buf.cost.resize(n + 1);
  const Vec3* x = xr ? xr : g.x.data();
  // (The split's costs: the same whatever the thread that computes them.)
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    for (auto p = list.start[i]; p < list.start[i + 1]; ++p) buf.row[p] = static_cast<std::int32_t>(i);
    if (threads > 1) buf.cost[i + 1] = detail::grain_cost(g, list, x, box.lx, box.ly, i);
  }
  if (threads > 1) {
    detail::split_by_cost(n, threads, buf);
  } else {
    buf.th[0].begin = 0;
    buf.th[0].end = n;
  }
  std::size_t reach = 0;  // the highest halo end of the threads below
  for (int t = 0; t < threads; ++t) {
    ThreadScratch& S = buf.th[t];
    S.hi = S.upper = S.end;
    for (std::size_t i = S.begin; i < S.end; ++i)
      for (auto p = list.start[i]; p < list.start[i + 1]; ++p) {
        const auto j = static_cast<std::size_t>(list.j[p]);
        if (j >= S.end && S.upper == S.end) S.upper = i;  // the first row reaching the halo
        S.hi = std::max(S.hi, j + 1);
      }
    S.shared = std::min(S.end, std::max(S.begin, reach));
    reach = std::max(reach, S.hi);
  }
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
