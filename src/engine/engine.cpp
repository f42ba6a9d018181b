#include "engine/engine.hpp"

#include <cmath>
#include <stdexcept>

#include "model/law.hpp"

namespace chute {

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
    : g_(std::move(grains)), box_(box), p_(model), opt_(opt), nb_(opt.neighbor) {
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
      nb_(opt.neighbor), tally_(s.energy), time_(s.time), step_(s.step) {
  opt_.neighbor.threads = opt_.threads;
  nb_ = NeighborBuilder(opt_.neighbor);
  nb_.restore(std::move(s.x_at_build), s.builds);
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
                                                         opt_.threads, false, buf_, tally_,
                                                         nullptr, nullptr);
  });
}

template <class L>
void Engine::run(const L& law, std::int64_t nsteps, bool record_last) {
  const std::size_t n = g_.size();
  const double dt = p_.dt, half = 0.5 * dt;
  const int T = opt_.threads;
  for (std::int64_t s = 0; s < nsteps; ++s) {
    double gw = 0.0;
    // First half kick and drift; gravity's work is m g · Δx over the drift.
#pragma omp parallel for num_threads(T) schedule(static) reduction(+ : gw)
    for (std::size_t i = 0; i < n; ++i) {
      if (g_.fixed[i]) continue;
      g_.v[i] += half * g_.inv_m[i] * g_.f[i];
      g_.w[i] += half * g_.inv_I[i] * g_.t[i];
      const Vec3 dx = dt * g_.v[i];
      g_.x[i] += dx;
      gw += g_.m[i] * grav_.dot(dx);
    }
    tally_.gravity_work += gw;
    if (nb_.needs_rebuild(g_)) nb_.build(g_, box_, list_);
    const bool rec = record_last && s == nsteps - 1;
    if (rec)
      compute_forces<L, true>(g_, box_, list_, law, grav_, dt, T, true, buf_, tally_, &elastic_,
                              &records_);
    else
      compute_forces<L, false>(g_, box_, list_, law, grav_, dt, T, true, buf_, tally_, nullptr,
                               nullptr);
#pragma omp parallel for num_threads(T) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (g_.fixed[i]) continue;
      g_.v[i] += half * g_.inv_m[i] * g_.f[i];
      g_.w[i] += half * g_.inv_I[i] * g_.t[i];
    }
    ++step_;
    time_ += dt;
  }
  if (record_last) {
    compact_.clear();
    for (const auto& c : records_)
      if (c.i >= 0) compact_.push_back(c);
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
  return Snapshot{g_, box_, p_, time_, step_, theta_, stage, false, &compact_, tally_, elastic_, z_base_};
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
  const std::size_t n = g_.size();
  std::size_t b = n * (5 * sizeof(Vec3) + 4 * sizeof(double) + 1 + 3 * sizeof(std::int32_t));
  b += n * sizeof(Vec3);  // positions at last build
  b += list_.start.capacity() * 4 + list_.j.capacity() * 4 + list_.sx.capacity() * 2 +
       list_.touching.capacity() * 2 + list_.history.capacity() * sizeof(double);
  for (const auto& v : buf_.f) b += v.capacity() * sizeof(Vec3);
  for (const auto& v : buf_.t) b += v.capacity() * sizeof(Vec3);
  return b;
}

}  // namespace chute
