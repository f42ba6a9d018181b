#include "engine/engine.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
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
  std::unique_ptr<StepProfile> profile;  // when CHUTELAB_STEP_PROFILE is set
};

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }
double thread_cpu_s() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
bool profile_asked() {
  const char* v = std::getenv("CHUTELAB_STEP_PROFILE");
  return v && *v && std::string(v) != "0";
}

// One thread's clock in the step loop: adds the wall time since the last lap to a phase, and
// the thread CPU time of the work phases (a no-op unless profiling).
class Laps {
 public:
  explicit Laps(StepProfile::Thread* p) : p_(p) {
    if (p_) last_ = Clock::now();
  }
  void lap(double StepProfile::Thread::*phase) {
    if (!p_) return;
    const auto now = Clock::now();
    p_->*phase += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }
  void cpu_begin() {
    if (p_) cpu0_ = thread_cpu_s();
  }
  void cpu_end(double StepProfile::Thread::*phase) {
    if (p_) p_->*phase += thread_cpu_s() - cpu0_;
  }
  StepProfile::Thread* get() const { return p_; }

 private:
  StepProfile::Thread* p_;
  Clock::time_point last_;
  double cpu0_ = 0;
};
}  // namespace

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
  if (profile_asked()) ws_->profile = std::make_unique<StepProfile>();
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
  grav_ = s.gravity;  // the saved forces include it already: set without touching them
  if (profile_asked()) ws_->profile = std::make_unique<StepProfile>();
}

void Engine::set_model(const ModelParams& p) {
  p_ = p;
  list_.set_history_size(p_.history_size());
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
// only needed once the sum of those bounds exceeds skin/2. A call's steps run in one parallel
// team, rebuilds included (a team that wakes once per call, not once per rebuild). Per step,
// each thread evaluates its pairs (those reaching into the next thread's grains first, then it
// hands that halo over), moves the grains no other thread's pairs reach, waits for the lower
// thread's halo, moves the rest, and meets the others at one barrier (plus one when the exact
// rebuild test runs, and a few inside a rebuild). Results do not depend on how steps are split
// into calls.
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

// One call's steps: the pieces every thread runs, and the order they run in.
template <class L>
class Engine::StepLoop {
 public:
  StepLoop(Engine& e, const L& law, std::int64_t nsteps, bool record_last)
      : e_(e), law_(law), ws_(*e.ws_), buf_(ws_.buf), nsteps_(nsteps), record_last_(record_last),
        nthreads_(e.opt_.threads), dt_(e.p_.dt), bound_limit_(0.5 * e.nb_.options().skin * (1.0 - kBoundMargin)) {
    // Two slots per thread, by step parity: a thread may write the next step's results while
    // another still reads this step's.
    if (static_cast<int>(ws_.slots.size()) < 2 * nthreads_) ws_.slots.resize(2 * nthreads_);
    if (ws_.n_flags < nthreads_) {
      ws_.halo_flags = std::make_unique<StepFlag[]>(nthreads_);
      ws_.n_flags = nthreads_;
    }
    prof_ = ws_.profile.get();
    if (prof_ && static_cast<int>(prof_->threads.size()) < nthreads_) prof_->threads.resize(nthreads_);
  }

  void run();

 private:
  StepSlot& slot(int t, std::int64_t step) { return ws_.slots[2 * t + (step & 1)]; }
  void update(std::size_t b, std::size_t end, Kick kick, bool halo, StepSlot& sl, bool first);
  void update_own(int t, Kick kick, StepSlot& sl, bool halo, Share part);
  bool after_drift(double& bound, std::int64_t step);
  void add_gravity_work(std::int64_t step);
  void prepare();
  bool rebuild_in_team(int t, Laps& laps);
  bool whole(Kick kick);
  void team(std::int64_t& s, bool& rebuild);
  bool thread_step(int t, std::int64_t& sl, double& bound, Laps& laps);

  Engine& e_;
  const L& law_;
  Workspace& ws_;
  ForceBuffers& buf_;
  const std::int64_t nsteps_;
  const bool record_last_;
  const int nthreads_;
  const double dt_, bound_limit_;
  StepProfile* prof_ = nullptr;
};

// Grains [b, end) get `kick`; `halo`: first add the threads' halo forces (several threads);
// `first`: the thread's first range of this step (else its results add to the slot's).
template <class L>
void Engine::StepLoop<L>::update(std::size_t b, std::size_t end, Kick kick, bool halo, StepSlot& sl, bool first) {
  Grains& g = e_.g_;
  Vec3* X = g.x.data();
  Vec3* V = g.v.data();
  Vec3* W = g.w.data();
  Vec3* F = g.f.data();
  Vec3* TQ = g.t.data();
  const double* M = g.m.data();
  const double* IM = g.inv_m.data();
  const double* II = g.inv_I.data();
  const std::uint8_t* FIX = g.fixed.data();
  const double dt = dt_, half = 0.5 * dt;
  double gw = 0.0, vmax2 = 0.0;
  // The kernel adds contacts straight into g.f / g.t: once a drift has used the forces,
  // they are reset here to gravity and zero (the kernel then skips that pass). After a lone
  // second half kick (Kick::Last) they stay: a call ends there, and set_gravity, views and
  // checkpoints read them.
  const bool reset = kick != Kick::Last;
  if (halo) force_halo_add(g, nthreads_, buf_, b, end);
  const Vec3 grav = e_.grav_;
  for (std::size_t i = b; i < end; ++i) {
    if (FIX[i]) {
      if (reset) F[i] = TQ[i] = Vec3::Zero();
      continue;
    }
    const Vec3 dv = half * IM[i] * F[i], dw = half * II[i] * TQ[i];
    if (reset) {
      F[i] = M[i] * grav;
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
    gw += M[i] * grav.dot(dx);
    vmax2 = std::max(vmax2, V[i].squaredNorm());
  }
  sl.gw = first ? gw : sl.gw + gw;
  sl.vmax2 = first ? vmax2 : std::max(sl.vmax2, vmax2);
}

// A thread's grains in the order the step loop updates them: first those no other thread's
// pairs reach (right after its own evaluation, no waiting), then, once all have met, those
// in a lower thread's halo. The same order everywhere keeps the sums independent of where a
// call begins or ends.
template <class L>
void Engine::StepLoop<L>::update_own(int t, Kick kick, StepSlot& sl, bool halo, Share part) {
  const ThreadScratch& S = buf_.th[t];
  if (part != Share::Halo) update(S.shared, S.end, kick, false, sl, true);
  if (part != Share::Own) update(S.begin, S.shared, kick, halo, sl, false);
}

// After a drift: the rebuild decision, the same in every thread. `bound` is that thread's copy
// of drift_bound_. The bound is summed in floating point, the displacements too: the exact
// test runs a little before the bound reaches skin/2, so rounding can never skip a rebuild
// that the exact test would make (the decision then equals the exact test, whatever the
// bound's history: after a restart, or with steps split into calls differently).
template <class L>
bool Engine::StepLoop<L>::after_drift(double& bound, std::int64_t step) {
  double vmax2 = 0.0;
  for (int t = 0; t < nthreads_; ++t) vmax2 = std::max(vmax2, slot(t, step).vmax2);
  bound += std::sqrt(vmax2) * dt_;
  return bound > bound_limit_;
}

template <class L>
void Engine::StepLoop<L>::add_gravity_work(std::int64_t step) {  // threads in order
  for (int t = 0; t < nthreads_; ++t) e_.tally_.gravity_work += slot(t, step).gw;
}

// The split among threads, from the list and the positions it was built at.
template <class L>
void Engine::StepLoop<L>::prepare() {
  const auto& xb = e_.nb_.x_at_build();
  force_prepare(e_.g_, e_.list_, e_.box_, nthreads_, buf_, xb.size() == e_.g_.size() ? xb.data() : nullptr);
}

// The rebuild and the new split by the running team (every thread calls it): the same list and
// split as NeighborBuilder::build and prepare() give. False when the build failed (the caller
// rethrows its error once the team has ended).
template <class L>
bool Engine::StepLoop<L>::rebuild_in_team(int t, Laps& laps) {
  StepBarrier& barrier = *ws_.step_barrier;
  const TeamMeet meet = [&barrier] { barrier.wait(); };
  if (!e_.nb_.build_in_team(t, e_.g_, e_.box_, e_.list_, meet)) return false;
  const Grains& g = e_.g_;
  if (t == 0) prepare_size(g, e_.list_, nthreads_, buf_);
  barrier.wait();
  prepare_rows(t, nthreads_, g, e_.list_, e_.box_, buf_, e_.nb_.x_at_build().data());
  barrier.wait();
  if (t == 0) prepare_split(g.size(), nthreads_, buf_);
  barrier.wait();
  prepare_reach(t, e_.list_, buf_);
  barrier.wait();
  prepare_shared(t, buf_);
  laps.lap(&StepProfile::Thread::rebuild);
  return true;
}

// One update of every grain, in its own parallel region, with the rebuild decision.
template <class L>
bool Engine::StepLoop<L>::whole(Kick kick) {
#pragma omp parallel num_threads(nthreads_)
  {
    const int t = omp_get_thread_num();
    StepSlot& sl = slot(t, 0);
    update_own(t, kick, sl, false, Share::All);
    sl.moved = kick != Kick::Last && e_.nb_.moved_past_half_skin(e_.g_, buf_.th[t].begin, buf_.th[t].end);
  }
  if (kick == Kick::Last) return false;
  add_gravity_work(0);
  bool any = false;
  for (int t = 0; t < nthreads_; ++t) any |= slot(t, 0).moved != 0;
  return after_drift(e_.drift_bound_, 0) && any;
}

// Thread t's step sl + 1: forces, its grains' update, the step's end; then the rebuild test and,
// when it asks for one before the call's last plain step, the rebuild by the team. False when
// the team's steps end here (the call's end, a record step next, or a failed rebuild).
template <class L>
bool Engine::StepLoop<L>::thread_step(int t, std::int64_t& sl, double& bound, Laps& laps) {
  StepFlag* halo_flags = ws_.halo_flags.get();
  StepBarrier& barrier = *ws_.step_barrier;
  const std::int64_t stop_at = record_last_ ? nsteps_ - 1 : nsteps_;
  laps.cpu_begin();
  force_thread<L, false, true>(e_.g_, e_.box_, e_.list_, law_, e_.grav_, dt_, buf_, t, /*preset=*/true,
                               [&] { halo_flags[t].publish(sl + 1); });
  laps.cpu_end(&StepProfile::Thread::cpu_force);
  laps.lap(&StepProfile::Thread::force);
  ++sl;
  const Kick kick = sl < nsteps_ ? Kick::Between : Kick::Last;
  StepSlot& mine = slot(t, sl);
  mine.tally = buf_.th[t].tally;
  laps.cpu_begin();
  update_own(t, kick, mine, false, Share::Own);  // the grains only this thread's pairs reach
  laps.cpu_end(&StepProfile::Thread::cpu_update);
  laps.lap(&StepProfile::Thread::update);
  // The grains in a lower thread's halo, once that thread has written it (and reads them no
  // more this step).
  for (int u = 0; u < t; ++u)
    if (buf_.th[u].hi > buf_.th[t].begin) halo_flags[u].wait_for(sl);
  laps.lap(&StepProfile::Thread::halo_wait);
  laps.cpu_begin();
  update_own(t, kick, mine, nthreads_ > 1, Share::Halo);
  laps.cpu_end(&StepProfile::Thread::cpu_halo);
  laps.lap(&StepProfile::Thread::update);
  barrier.wait();
  if (t == 0) {
    for (int u = 0; u < nthreads_; ++u) add_dissipation(e_.tally_, slot(u, sl).tally);
    ++e_.step_;
    e_.time_ += dt_;
  }
  if (StepProfile::Thread* p = laps.get()) {
    ++p->steps;
    p->halo_grains += static_cast<std::int64_t>(buf_.th[t].hi - buf_.th[t].end);
    p->shared_grains += static_cast<std::int64_t>(buf_.th[t].shared - buf_.th[t].begin);
  }
  bool again = false;
  if (kick == Kick::Between) {
    if (t == 0) add_gravity_work(sl);
    if (after_drift(bound, sl)) {
      mine.moved = e_.nb_.moved_past_half_skin(e_.g_, buf_.th[t].begin, buf_.th[t].end);
      barrier.wait();
      for (int k = 0; k < nthreads_; ++k) again |= slot(k, sl).moved != 0;
    }
  }
  laps.lap(&StepProfile::Thread::barrier);
  if (kick == Kick::Last || sl >= stop_at) return false;
  if (again) {
    laps.cpu_begin();
    const bool built = rebuild_in_team(t, laps);
    laps.cpu_end(&StepProfile::Thread::cpu_rebuild);
    if (!built) return false;
    bound = 0.0;
    if (t == 0 && prof_) ++prof_->team_builds;
  }
  return true;
}

// Steps from s on in one parallel team, until the call's end, or a record step (then
// `rebuild`: the rebuild test before it asked for one).
template <class L>
void Engine::StepLoop<L>::team(std::int64_t& s, bool& rebuild) {
  const std::int64_t first = s;
  std::int64_t s_end = s;
  bool rebuild_end = false;
  double bound_end = e_.drift_bound_;
  StepFlag* halo_flags = ws_.halo_flags.get();
  for (int t = 0; t < nthreads_; ++t) halo_flags[t].step.store(first, std::memory_order_relaxed);
  ws_.step_barrier->reset(nthreads_);
  if (prof_) ++prof_->teams;
#pragma omp parallel num_threads(nthreads_)
  {
    const int t = omp_get_thread_num();
    std::int64_t sl = first;
    double bound = e_.drift_bound_;
    Laps laps(prof_ ? &prof_->threads[t] : nullptr);
    while (thread_step(t, sl, bound, laps)) {
    }
    if (t == 0) {
      s_end = sl;
      // The rebuild test of a step just before a record step (the only case left to the
      // caller): it ran in every thread alike, so thread 0's copy of it says.
      rebuild_end = sl < nsteps_ && bound > bound_limit_ && [&] {
        bool any = false;
        for (int k = 0; k < nthreads_; ++k) any |= slot(k, sl).moved != 0;
        return any;
      }();
      bound_end = bound;
    }
  }
  if (auto err = e_.nb_.take_error()) std::rethrow_exception(err);
  s = s_end;
  rebuild = rebuild_end;
  e_.drift_bound_ = bound_end;
}

template <class L>
void Engine::StepLoop<L>::run() {
  // The step loop's threads wait for one another by hand: a team smaller than asked for (inside
  // another parallel region, or under OMP_THREAD_LIMIT) would wait for ever.
  const bool nested = omp_get_active_level() >= omp_get_max_active_levels();
  if (nthreads_ > 1 && (nested || omp_get_thread_limit() < nthreads_))
    throw std::runtime_error("the engine needs a team of " + std::to_string(nthreads_) + " OpenMP threads, but " +
                             (nested ? std::string("it was called inside a parallel region that allows no nested team")
                                     : "OMP_THREAD_LIMIT is " + std::to_string(omp_get_thread_limit())));
  const auto t0 = Clock::now();
  double inside = 0;
  prepare();
  bool rebuild = whole(Kick::First);
  std::int64_t s = 0;
  while (s < nsteps_) {
    if (rebuild) {
      e_.nb_.build(e_.g_, e_.box_, e_.list_);
      e_.drift_bound_ = 0.0;
      prepare();
    }
    if (record_last_ && s == nsteps_ - 1) {  // a record step: plain evaluation with records
      compute_forces<L, true>(e_.g_, e_.box_, e_.list_, law_, e_.grav_, dt_, nthreads_, true, buf_, e_.tally_,
                              &e_.elastic_, &e_.records_, /*prepare=*/false);
      ++e_.step_;
      e_.time_ += dt_;
      ++s;
      whole(Kick::Last);
      break;
    }
    const auto ti = Clock::now();
    team(s, rebuild);
    inside += seconds_since(ti);
  }
  if (prof_) prof_->outside_s += seconds_since(t0) - inside;
}

template <class L>
void Engine::run(const L& law, std::int64_t nsteps, bool record_last) {
  const std::int64_t builds0 = nb_.builds();
  StepLoop<L>(*this, law, nsteps, record_last).run();
  if (ws_->profile) ws_->profile->builds += nb_.builds() - builds0;
}

void Engine::advance(std::int64_t nsteps) {
  if (nsteps <= 0) return;
  with_law([&](const auto& law) { run(law, nsteps, false); });
}

void Engine::advance_recording() {
  with_law([&](const auto& law) { run(law, 1, true); });
}

EngineView Engine::view() const { return EngineView{g_, box_, p_, time_, step_, grav_, &records_, tally_, elastic_}; }

EngineState Engine::state() const {
  EngineState s;
  s.grains = g_;
  s.list = list_;
  s.x_at_build = nb_.x_at_build();
  s.time = time_;
  s.step = step_;
  s.gravity = grav_;
  s.energy = tally_;
  s.builds = nb_.builds();
  return s;
}

const StepProfile* Engine::step_profile() const { return ws_->profile.get(); }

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
