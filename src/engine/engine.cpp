#include "engine/engine.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/force_kernel.hpp"
#include "engine/thread_sync.hpp"
#include "model/law.hpp"

namespace chute {

struct alignas(64) StepSlot {  // one thread's results of a step
  double gw = 0, vmax2 = 0;
  int moved = 0;
  KernelTally tally;
};

struct Engine::Workspace {
  ForceBuffers buf;
  std::vector<StepSlot> slots;
  std::unique_ptr<StepFlag[]> halo_flags;  // per thread: the last step whose halo is written
  int n_flags = 0;
  std::unique_ptr<StepBarrier> step_barrier = std::make_unique<StepBarrier>();
};

Engine::~Engine() = default;
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;

const char* to_string(DampingKind k) {
  switch (k) {
    case DampingKind::Restitution: return "restitution";
    case DampingKind::PerMass: return "per_mass";
    case DampingKind::None: return "none";
  }
  return "?";
}

double kinetic_energy(const Grains& g) {
  double e = 0;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (!g.fixed[i]) e += 0.5 * g.m[i] * g.v[i].squaredNorm();
  return e;
}

double rotational_energy(const Grains& g) {
  double e = 0;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (!g.fixed[i]) e += 0.5 * g.w[i].squaredNorm() / g.inv_I[i];
  return e;
}

Engine::Engine(Grains grains, Box box, ModelParams model, EngineOptions opt)
    : g_(std::move(grains)), box_(box), p_(model), opt_(opt), nb_(opt.neighbor), ws_(std::make_unique<Workspace>()) {
  opt_.neighbor.threads = opt_.threads;
  nb_ = NeighborBuilder(opt_.neighbor);
  list_.history_size = p_.history_size();
  grav_ = Vec3::Zero();
  set_theta(0.0);
  nb_.build(g_, box_, list_);
  evaluate_setup();
}

Engine::Engine(EngineState s, Box box, ModelParams model, EngineOptions opt)
    : g_(std::move(s.grains)), box_(box), p_(model), opt_(opt), list_(std::move(s.list)),
      nb_(opt.neighbor), ws_(std::make_unique<Workspace>()), tally_(s.energy), time_(s.time), step_(s.step) {
  opt_.neighbor.threads = opt_.threads;
  nb_ = NeighborBuilder(opt_.neighbor);
  nb_.restore(std::move(s.x_at_build), s.builds);
  drift_bound_ = nb_.max_displacement(g_);  // an upper bound that decides exactly as before
  list_.set_history_size(p_.history_size());
  // The saved forces already include the saved angle's gravity: set it without touching them.
  theta_ = s.theta_deg;
  const double t = theta_ * M_PI / 180.0;
  grav_ = Vec3(std::sin(t), 0.0, -std::cos(t));
}

void Engine::set_model(const ModelParams& p) {
  p_ = p;
  list_.set_history_size(p_.history_size());
}

void Engine::set_theta(double deg) {
  theta_ = deg;
  const double t = deg * M_PI / 180.0;
  set_gravity(Vec3(std::sin(t), 0.0, -std::cos(t)));
}

void Engine::set_gravity(const Vec3& g) {
  // The stored forces include gravity: swap it, so the next half kick already uses the new one.
  const Vec3 dg = g - grav_;
  for (std::size_t i = 0; i < g_.size(); ++i)
    if (!g_.fixed[i]) g_.f[i] += g_.m[i] * dg;
  grav_ = g;
}

// Instantiates the step loop for exactly the parts the model uses.
template <class F>
void Engine::with_law(F&& f) const {
  const LinearSpring spring{p_.k_n};
  auto with_damping = [&](auto tangential) {
    switch (p_.damping) {
      case DampingKind::Restitution:
        return f(Law<LinearSpring, RestitutionDamping, decltype(tangential)>{
            spring, RestitutionDamping{RestitutionDamping::factor(p_.e_n), p_.k_n}, tangential});
      case DampingKind::PerMass:
        return f(Law<LinearSpring, PerMassDamping, decltype(tangential)>{
            spring, PerMassDamping{p_.gamma_n}, tangential});
      case DampingKind::None:
        return f(Law<LinearSpring, NoDamping, decltype(tangential)>{spring, NoDamping{}, tangential});
    }
  };
  if (p_.frictional())
    with_damping(CoulombHistory{p_.k_t, p_.gamma_t, p_.mu});
  else
    with_damping(Frictionless{});
}

void Engine::evaluate_setup() {
  with_law([&](const auto& law) {
    compute_forces<std::decay_t<decltype(law)>, false>(g_, box_, list_, law, grav_, p_.dt,
                                                         opt_.threads, false, ws_->buf, tally_,
                                                         nullptr, nullptr);
  });
}

// Velocity Verlet. Between two force evaluations one pass over the grains does the second
// half kick of the last step, the first half kick and the drift of the next, gravity's work
// (m g · Δx over the drift) and the fastest speed. Grains move at most that speed times dt per
// step, so the exact rebuild test (some grain moved more than skin/2 since the last build) is
// only needed once the sum of those bounds exceeds skin/2. Steps between two rebuilds run in
// one parallel region. Per step, each thread evaluates its pairs (those reaching into the next
// thread's grains first, then it hands that halo over), moves the grains no other thread's
// pairs reach, waits for the lower thread's halo, moves the rest, and meets the others at one
// barrier (plus one when the exact rebuild test runs). Results do not depend on how steps are
// split into calls.
// Relative margin below skin/2 at which the displacement bound asks for the exact rebuild
// test: far above the rounding of either sum (~1e-10 relative over 1e5 steps).
constexpr double kBoundMargin = 1e-6;

// What one pass of the step loop does to a grain's velocities and position.
enum class Kick {
  First,    // a call's first step: first half kick and drift
  Between,  // between two steps: the last one's second half kick, the next one's first, drift
  Last,     // a call's end: the last step's second half kick only
};
// Which of a thread's grains a pass updates: those only its own pairs reach, those in a lower
// thread's halo, or all.
enum class Share { Own, Halo, All };

template <class L>
void Engine::run(const L& law, std::int64_t nsteps, bool record_last) {
  const std::size_t n = g_.size();
  const double dt = p_.dt, half = 0.5 * dt;
  const int nthreads = opt_.threads;
  ForceBuffers& buf = ws_->buf;
  std::vector<StepSlot>& slots = ws_->slots;
  // The step loop's threads wait for one another by hand: a team smaller than asked for (inside
  // another parallel region, or under OMP_THREAD_LIMIT) would wait for ever.
  const bool nested = omp_get_active_level() >= omp_get_max_active_levels();
  if (nthreads > 1 && (nested || omp_get_thread_limit() < nthreads))
    throw std::runtime_error("the engine needs a team of " + std::to_string(nthreads) + " OpenMP threads, but " +
                             (nested ? std::string("it was called inside a parallel region that allows no nested team")
                                     : "OMP_THREAD_LIMIT is " + std::to_string(omp_get_thread_limit())));
  const double half_skin = 0.5 * nb_.options().skin;
  // Two slots per thread, by step parity: a thread may write the next step's results while
  // another still reads this step's.
  if (static_cast<int>(slots.size()) < 2 * nthreads) slots.resize(2 * nthreads);
  auto slot = [&](int t, std::int64_t step) -> StepSlot& { return slots[2 * t + (step & 1)]; };

  // Grains [b, e) get `kick` (enum Kick above); `halo`: first add the threads'
  // halo forces (several threads); `first`: the thread's first range of this step (else its
  // results add to the slot's).
  auto update = [&](std::size_t b, std::size_t e, Kick kick, bool halo, StepSlot& sl, bool first) {
    Vec3* X = g_.x.data();
    Vec3* V = g_.v.data();
    Vec3* W = g_.w.data();
    Vec3* F = g_.f.data();
    Vec3* TQ = g_.t.data();
    const double* M = g_.m.data();
    const double* IM = g_.inv_m.data();
    const double* II = g_.inv_I.data();
    const std::uint8_t* FIX = g_.fixed.data();
    double gw = 0.0, vmax2 = 0.0;
    // The kernel adds contacts straight into g.f / g.t: once a drift has used the forces,
    // they are reset here to gravity and zero (the kernel then skips that pass). After a lone
    // second half kick (Kick::Last) they stay: a call ends there, and set_gravity, snapshots and
    // checkpoints read them.
    const bool reset = kick != Kick::Last;
    if (halo) force_halo_add(g_, nthreads, buf, b, e);
    const Vec3 g = grav_;
    for (std::size_t i = b; i < e; ++i) {
      if (FIX[i]) {
        if (reset) F[i] = TQ[i] = Vec3::Zero();
        continue;
      }
      const Vec3 dv = half * IM[i] * F[i], dw = half * II[i] * TQ[i];
      if (reset) {
        F[i] = M[i] * g;
        TQ[i] = Vec3::Zero();
      }
      if (kick != Kick::First) {
        V[i] += dv;
        W[i] += dw;
      }
      if (kick == Kick::Last) continue;
      V[i] += dv;
      W[i] += dw;
      const Vec3 dx = dt * V[i];
      X[i] += dx;
      gw += M[i] * grav_.dot(dx);
      vmax2 = std::max(vmax2, V[i].squaredNorm());
    }
    sl.gw = first ? gw : sl.gw + gw;
    sl.vmax2 = first ? vmax2 : std::max(sl.vmax2, vmax2);
  };
  // A thread's grains in the order the step loop updates them: first those no other thread's
  // pairs reach (right after its own evaluation, no waiting), then, once all have met, those
  // in a lower thread's halo. The same order everywhere keeps the sums independent of where a
  // call begins or ends.
  auto update_own = [&](int t, Kick kick, StepSlot& sl, bool halo, Share part) {
    const ThreadScratch& S = buf.th[t];
    if (part != Share::Halo) update(S.shared, S.end, kick, false, sl, true);
    if (part != Share::Own) update(S.begin, S.shared, kick, halo, sl, false);
  };
  auto moved = [&](std::size_t b, std::size_t e) { return nb_.moved_past_half_skin(g_, b, e); };
  // After a drift: gravity's work (threads in order) and the rebuild decision, the same in
  // every thread. `bound` is that thread's copy of drift_bound_.
  // The bound is summed in floating point, the displacements too: the exact test runs a
  // little before the bound reaches skin/2, so rounding can never skip a rebuild that the
  // exact test would make (the decision then equals the exact test, whatever the bound's
  // history: after a restart, or with steps split into calls differently).
  const double bound_limit = half_skin * (1.0 - kBoundMargin);
  auto after_drift = [&](double& bound, std::int64_t step) {
    double vmax2 = 0.0;
    for (int t = 0; t < nthreads; ++t) vmax2 = std::max(vmax2, slot(t, step).vmax2);
    bound += std::sqrt(vmax2) * dt;
    return bound > bound_limit;
  };
  auto add_gravity_work = [&](std::int64_t step) {
    for (int t = 0; t < nthreads; ++t) tally_.gravity_work += slot(t, step).gw;
  };
  // The split among threads, from the list and the positions it was built at.
  auto prepare = [&] { force_prepare(g_, list_, box_, nthreads, buf, nb_.x_at_build().size() == n ? nb_.x_at_build().data() : nullptr); };
  auto whole = [&](Kick kick) {  // one update of every grain, with the rebuild decision
#pragma omp parallel num_threads(nthreads)
    {
      const int t = omp_get_thread_num();
      StepSlot& sl = slot(t, 0);
      update_own(t, kick, sl, false, Share::All);
      sl.moved = kick != Kick::Last && moved(buf.th[t].begin, buf.th[t].end);
    }
    if (kick == Kick::Last) return false;
    add_gravity_work(0);
    bool any = false;
    for (int t = 0; t < nthreads; ++t) any |= slot(t, 0).moved != 0;
    return after_drift(drift_bound_, 0) && any;
  };

  prepare();
  bool rebuild = whole(Kick::First);
  std::int64_t s = 0;
  while (s < nsteps) {
    if (rebuild) {
      nb_.build(g_, box_, list_);
      drift_bound_ = 0.0;
      prepare();
    }
    if (record_last && s == nsteps - 1) {  // a record step: plain evaluation with records
      compute_forces<L, true>(g_, box_, list_, law, grav_, dt, nthreads, true, buf, tally_, &elastic_, &records_,
                              /*prepare=*/false);
      ++step_;
      time_ += dt;
      ++s;
      whole(Kick::Last);
      break;
    }
    const std::int64_t stop_at = record_last ? nsteps - 1 : nsteps;
    std::int64_t s_end = s;
    bool rebuild_end = false;
    double bound_end = drift_bound_;
    if (ws_->n_flags < nthreads) {
      ws_->halo_flags = std::make_unique<StepFlag[]>(nthreads);
      ws_->n_flags = nthreads;
    }
    StepFlag* halo_flags = ws_->halo_flags.get();
    for (int t = 0; t < nthreads; ++t) halo_flags[t].step.store(s, std::memory_order_relaxed);
    StepBarrier& barrier = *ws_->step_barrier;
    barrier.reset(nthreads);
#pragma omp parallel num_threads(nthreads)
    {
      const int t = omp_get_thread_num();
      std::int64_t sl = s;
      double bound = drift_bound_;
      for (;;) {
        force_thread<L, false, true>(g_, box_, list_, law, grav_, dt, buf, t, /*preset=*/true,
                                     [&] { halo_flags[t].publish(sl + 1); });
        ++sl;
        const Kick kick = sl < nsteps ? Kick::Between : Kick::Last;
        StepSlot& mine = slot(t, sl);
        mine.tally = buf.th[t].tally;
        update_own(t, kick, mine, false, Share::Own);  // the grains only this thread's pairs reach
        // The grains in a lower thread's halo, once that thread has written it (and reads
        // them no more this step).
        for (int u = 0; u < t; ++u)
          if (buf.th[u].hi > buf.th[t].begin) halo_flags[u].wait_for(sl);
        update_own(t, kick, mine, nthreads > 1, Share::Halo);
        barrier.wait();
        if (t == 0) {
          for (int u = 0; u < nthreads; ++u) add_dissipation(tally_, slot(u, sl).tally);
          ++step_;
          time_ += dt;
        }
        bool again = false;
        if (kick == Kick::Between) {
          if (t == 0) add_gravity_work(sl);
          if (after_drift(bound, sl)) {
            mine.moved = moved(buf.th[t].begin, buf.th[t].end);
            barrier.wait();
            for (int k = 0; k < nthreads; ++k) again |= slot(k, sl).moved != 0;
          }
        }
        if (kick == Kick::Last || again || sl >= stop_at) {
          if (t == 0) {
            s_end = sl;
            rebuild_end = again;
            bound_end = bound;
          }
          break;
        }
      }
    }
    s = s_end;
    rebuild = rebuild_end;
    drift_bound_ = bound_end;
  }
}

void Engine::advance(std::int64_t nsteps) {
  if (nsteps <= 0) return;
  with_law([&](const auto& law) { run(law, nsteps, false); });
}

void Engine::advance_recording() {
  with_law([&](const auto& law) { run(law, 1, true); });
}

Snapshot Engine::snapshot(const std::string& stage) const {
  return Snapshot{g_, box_, p_, time_, step_, theta_, stage, false, &records_, tally_, elastic_, z_base_};
}

EngineState Engine::state() const {
  EngineState s;
  s.grains = g_;
  s.list = list_;
  s.x_at_build = nb_.x_at_build();
  s.time = time_;
  s.step = step_;
  s.theta_deg = theta_;
  s.energy = tally_;
  s.builds = nb_.builds();
  return s;
}

std::size_t Engine::memory_bytes() const {
  // Every array the engine holds, at its allocated size: grains, pair list with history,
  // the neighbour builder (cells, previous list), force buffers and contact records.
  const Grains& g = g_;
  std::size_t b = (g.x.capacity() + g.v.capacity() + g.w.capacity() + g.f.capacity() + g.t.capacity()) * sizeof(Vec3) +
                  (g.r.capacity() + g.m.capacity() + g.inv_m.capacity() + g.inv_I.capacity()) * sizeof(double) +
                  g.fixed.capacity() + (g.id.capacity() + g.image_x.capacity() + g.image_y.capacity()) * 4;
  b += (list_.start.capacity() + list_.j.capacity()) * 4 + list_.sx.capacity() + list_.sy.capacity() +
       list_.touching.capacity() + list_.sliding.capacity() + list_.history.capacity() * sizeof(double);
  b += nb_.memory_bytes() + ws_->buf.bytes() + records_.capacity() * sizeof(ContactRecord);
  return b;
}

}  // namespace chute
