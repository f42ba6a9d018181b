// The optimised engine (packed contact kernel, Verlet lists carrying history, re-sorting,
// fused integration, rebuild skipping) against a plain O(N²) reference that shares only the
// contact law: every pair every step, history in a map keyed by grain ids, minimum images,
// textbook velocity Verlet. Same trajectory to round-off, at 1 and 2 threads, for the law
// variants the engine compiles; and a stored kinetic energy for one short run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>

#include "chute/incline.hpp"
#include "chute/packing.hpp"
#include "model/contact_time.hpp"
#include "model/law.hpp"
#include "test_util.hpp"

using namespace chute;

namespace {

// The reference simulation: grains by id, unwrapped positions, no list, no sorting.
class Reference {
 public:
  Reference(const Grains& g, const Box& box, const ModelParams& m, const Vec3& grav)
      : g_(g), box_(box), m_(m), grav_(grav) {
    forces(false);
  }
  void step() {
    const double h = 0.5 * m_.dt;
    for (std::size_t i = 0; i < g_.size(); ++i) {
      if (g_.fixed[i]) continue;
      g_.v[i] += h * g_.inv_m[i] * g_.f[i];
      g_.w[i] += h * g_.inv_I[i] * g_.t[i];
      g_.x[i] += m_.dt * g_.v[i];
    }
    forces(true);
    for (std::size_t i = 0; i < g_.size(); ++i) {
      if (g_.fixed[i]) continue;
      g_.v[i] += h * g_.inv_m[i] * g_.f[i];
      g_.w[i] += h * g_.inv_I[i] * g_.t[i];
    }
  }
  const Grains& grains() const { return g_; }
  std::size_t contacts() const { return contacts_; }
  double diss() const { return diss_; }

 private:
  template <class L>
  void forces_with(const L& law, bool advance) {
    const std::size_t n = g_.size();
    for (std::size_t i = 0; i < n; ++i) {
      g_.f[i] = g_.fixed[i] ? Vec3::Zero() : Vec3(g_.m[i] * grav_);
      g_.t[i] = Vec3::Zero();
    }
    contacts_ = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = i + 1; k < n; ++k) {
        if (g_.fixed[i] && g_.fixed[k]) continue;
        const auto key = std::make_pair(std::min(g_.id[i], g_.id[k]), std::max(g_.id[i], g_.id[k]));
        const Vec3 del = box_.min_image(g_.x[i] - g_.x[k]);
        const double r = del.norm();
        if (r >= g_.r[i] + g_.r[k]) {
          if (advance) hist_.erase(key);
          continue;
        }
        ++contacts_;
        ContactGeometry geo;
        geo.n = del / r;
        geo.overlap = g_.r[i] + g_.r[k] - r;
        const double mi = g_.m[i], mk = g_.m[k];
        geo.meff = g_.fixed[i] ? mk : (g_.fixed[k] ? mi : mi * mk / (mi + mk));
        const Vec3 vr = g_.v[i] - g_.v[k];
        geo.vn = vr.dot(geo.n);
        geo.vt = vr - geo.vn * geo.n + geo.n.cross(g_.r[i] * g_.w[i] + g_.r[k] * g_.w[k]);
        geo.dt = advance ? m_.dt : 0.0;
        // The map holds δ_t of the lower id relative to the higher.
        const double sign = g_.id[i] == key.first ? 1.0 : -1.0;
        Vec3 s = sign * (hist_.count(key) ? hist_[key] : Vec3::Zero());
        const ContactResult res = law.evaluate(geo, s);
        if (advance) {
          hist_[key] = sign * s;
          diss_ += res.diss_normal + res.diss_tangential + res.diss_sliding;
        }
        const Vec3 force = res.fn * geo.n + res.ft, tor = geo.n.cross(res.ft);
        g_.f[i] += force;
        g_.f[k] -= force;
        g_.t[i] -= g_.r[i] * tor;
        g_.t[k] -= g_.r[k] * tor;
      }
  }
  void forces(bool advance) {
    const LinearSpring spring{m_.k_n};
    const CoulombHistory coulomb{m_.k_t, m_.gamma_t, m_.mu};
    switch (m_.damping) {
      case DampingKind::Restitution: {
        const RestitutionDamping d{RestitutionDamping::factor(m_.e_n), m_.k_n};
        if (m_.frictional()) forces_with(Law<LinearSpring, RestitutionDamping, CoulombHistory>{spring, d, coulomb}, advance);
        else forces_with(Law<LinearSpring, RestitutionDamping, Frictionless>{spring, d, {}}, advance);
        break;
      }
      case DampingKind::PerMass:
        forces_with(Law<LinearSpring, PerMassDamping, CoulombHistory>{spring, PerMassDamping{m_.gamma_n}, coulomb}, advance);
        break;
      case DampingKind::None:
        forces_with(Law<LinearSpring, NoDamping, CoulombHistory>{spring, NoDamping{}, coulomb}, advance);
        break;
    }
  }

  Grains g_;
  Box box_;
  ModelParams m_;
  Vec3 grav_;
  std::map<std::pair<int, int>, Vec3> hist_;
  std::size_t contacts_ = 0;
  double diss_ = 0.0;
};

// A fixed floor and four layers of grains on a square lattice slightly closer than their
// mean diameter: hundreds of contacts from the first step, which push the block apart while
// gravity (tilted) and friction act, in a 6 x 6 periodic box.
Grains pile(unsigned seed) {
  const Box box{6.0, 6.0};
  const double rho = density_for_unit_mean_mass(0.9, 1.1), a = 1.02;  // lattice spacing
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Grains g;
  add_floor(g, box, rho);
  for (int layer = 0; layer < 4; ++layer)
    for (int iy = 0; iy < 6; ++iy)
      for (int ix = 0; ix < 6; ++ix) {
        const Vec3 p(ix + 0.5 + 0.004 * (u(rng) - 0.5), iy + 0.5 + 0.004 * (u(rng) - 0.5), 1.01 + a * layer);
        const auto k = g.add(p, 0.505 + 0.01 * u(rng), rho, false);
        g.v[k] = 0.3 * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
        g.w[k] = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
      }
  return g;
}

// Unwrapped position of every grain, by id.
std::vector<Vec3> by_id(const Grains& g, const Box& box, bool unwrap) {
  std::vector<Vec3> out(g.size());
  for (std::size_t i = 0; i < g.size(); ++i)
    out[g.id[i]] = g.x[i] + (unwrap ? Vec3(g.image_x[i] * box.lx, g.image_y[i] * box.ly, 0) : Vec3::Zero());
  return out;
}

struct Variant {
  DampingKind damping;
  double mu;
  int threads;
  int chunks;         // of 250 steps (fewer with several threads: each step synchronises them)
  bool sort = true;   // unsorted: every thread's pairs reach far into the others' grains
};

}  // namespace

class EngineVsReference : public ::testing::TestWithParam<Variant> {};

TEST_P(EngineVsReference, SameTrajectoryToRoundOff) {
  const Variant v = GetParam();
  const Box box{6.0, 6.0};
  ModelParams m = tu::model(2e4, 0.5, v.mu, v.damping);
  m.gamma_n = 200.0;
  m.dt = contact_time(2e4, 0.5, 0.5) / 40.0;
  const Vec3 grav(std::sin(0.4), 0.0, -std::cos(0.4));
  Grains g = pile(7);
  Reference ref(g, box, m, grav);
  EngineOptions opt = tu::options(v.threads, 0.15);
  opt.neighbor.sort = v.sort;
  Engine e(std::move(g), box, m, opt);
  e.set_gravity(grav);
  // Settings the reference does not have: re-sorting, rebuild skipping; they must not matter.
  std::size_t most = 0;
  for (int chunk = 0; chunk < v.chunks; ++chunk) {
    e.advance(250);
    for (int s = 0; s < 250; ++s) ref.step();
    most = std::max(most, ref.contacts());
  }
  EXPECT_GT(most, 250u) << "the pile must have many simultaneous contacts";
  EXPECT_GT(e.neighbor_builds(), 1);
  const auto xe = by_id(e.grains(), box, true), xr = by_id(ref.grains(), box, false);
  const auto vr0 = [&] {
    std::vector<Vec3> o(ref.grains().size());
    for (std::size_t i = 0; i < o.size(); ++i) o[ref.grains().id[i]] = ref.grains().v[i];
    return o;
  }();
  std::vector<Vec3> vel_e(e.grains().size());
  for (std::size_t i = 0; i < vel_e.size(); ++i) vel_e[e.grains().id[i]] = e.grains().v[i];
  double dx = 0, dv = 0;
  for (std::size_t k = 0; k < xe.size(); ++k) {
    dx = std::max(dx, (xe[k] - xr[k]).norm());
    dv = std::max(dv, (vel_e[k] - vr0[k]).norm());
  }
  EXPECT_LT(dx, 1e-9);
  EXPECT_LT(dv, 1e-7);
  const double ke_e = kinetic_energy(e.grains()), ke_r = kinetic_energy(ref.grains());
  EXPECT_NEAR(ke_e, ke_r, 1e-9 * ke_r);
  const double de = e.energy().diss_normal + e.energy().diss_tangential + e.energy().diss_sliding;
  EXPECT_NEAR(de, ref.diss(), 1e-9 * ref.diss());
  EXPECT_GT(ref.diss(), 1.0);
}

INSTANTIATE_TEST_SUITE_P(Laws, EngineVsReference,
                         ::testing::Values(Variant{DampingKind::Restitution, 0.5, 1, 6},
                                           Variant{DampingKind::Restitution, 0.5, 2, 2},
                                           Variant{DampingKind::PerMass, 0.5, 1, 6},
                                           Variant{DampingKind::PerMass, 0.3, 2, 2},
                                           Variant{DampingKind::Restitution, 0.5, 3, 2},
                                           Variant{DampingKind::PerMass, 0.5, 2, 2, false},
                                           Variant{DampingKind::Restitution, 0.0, 1, 6},
                                           Variant{DampingKind::None, 0.2, 1, 6}));

// One fixed short run, its kinetic energy stored: any change of the physics (not of the
// round-off) moves it by far more than the tolerance.
TEST(EngineRegression, StoredKineticEnergyOfAShortRun) {
  const Box box{6.0, 6.0};
  ModelParams m = tu::model(2e4, 0.8, 0.5);
  m.dt = contact_time(2e4, 0.5, 0.8) / 40.0;
  Engine e(pile(11), box, m, tu::options(1, 0.2));
  tilt(e, 24.0);
  e.advance(800);
  // Computed by this engine when the test was written (and equal, to round-off, to the
  // reference above); round-off across compilers and SIMD widths stays far below 1e-8.
  const double stored = 454.44970024815302;
  EXPECT_NEAR(kinetic_energy(e.grains()), stored, 1e-8 * stored);
}

// With several threads the forces of a grain are summed in an order fixed by the split of the
// grains among threads, which the engine takes from the list alone: a run gives the same bits
// however its steps are split into calls, and again when repeated (5 and 8 threads:
// oversubscribed on a 2-core machine; at 8 a slab is thinner than the pairs' reach, so a
// thread's halo spans several threads' grains). `d` advances one step per call, so each of its rebuilds runs before a
// call's team starts, by NeighborBuilder::build; `a` rebuilds inside its team
// (build_in_team): the same list and split, the same bits.
TEST(EngineThreads, SameBitsHoweverStepsAreSplitIntoCalls) {
  const Box box{6.0, 6.0};
  ModelParams m = tu::model(2e4, 0.7, 0.5);
  m.dt = contact_time(2e4, 0.5, 0.7) / 40.0;
  for (int threads : {2, 3, 5, 8}) {
    Engine a(pile(5), box, m, tu::options(threads, 0.15)), b(pile(5), box, m, tu::options(threads, 0.15)),
        c(pile(5), box, m, tu::options(threads, 0.15)), d(pile(5), box, m, tu::options(threads, 0.15));
    for (Engine* e : {&a, &b, &c, &d}) tilt(*e, 26.0);
    a.advance(700);
    for (int k : {1, 99, 250, 350}) b.advance(k);
    c.advance(700);
    for (int k = 0; k < 700; ++k) d.advance(1);
    ASSERT_GT(a.neighbor_builds(), 2) << "the runs must cross rebuilds";
    ASSERT_EQ(a.neighbor_builds(), d.neighbor_builds());
    for (std::size_t i = 0; i < a.grains().size(); ++i) {
      ASSERT_EQ(a.grains().id[i], b.grains().id[i]);
      ASSERT_EQ(a.grains().id[i], d.grains().id[i]);
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(a.grains().x[i][k], b.grains().x[i][k]) << threads << " threads, grain " << i;
        ASSERT_EQ(a.grains().v[i][k], b.grains().v[i][k]) << threads << " threads, grain " << i;
        ASSERT_EQ(a.grains().x[i][k], c.grains().x[i][k]) << threads << " threads, grain " << i;
        ASSERT_EQ(a.grains().x[i][k], d.grains().x[i][k]) << threads << " threads, grain " << i;
        ASSERT_EQ(a.grains().w[i][k], d.grains().w[i][k]) << threads << " threads, grain " << i;
      }
    }
    EXPECT_EQ(a.energy().diss_normal, b.energy().diss_normal);
    EXPECT_EQ(a.energy().gravity_work, b.energy().gravity_work);
    EXPECT_EQ(a.energy().diss_sliding, d.energy().diss_sliding);
  }
}

// The step profile (CHUTELAB_STEP_PROFILE=1) reads clocks only: the same bits as without it,
// and it accounts for every step of every thread and every rebuild.
TEST(EngineThreads, StepProfileChangesNoBit) {
  const Box box{6.0, 6.0};
  ModelParams m = tu::model(2e4, 0.7, 0.5);
  m.dt = contact_time(2e4, 0.5, 0.7) / 40.0;
  Engine plain(pile(5), box, m, tu::options(2, 0.15));
  ::setenv("CHUTELAB_STEP_PROFILE", "1", 1);
  Engine timed(pile(5), box, m, tu::options(2, 0.15));
  ::unsetenv("CHUTELAB_STEP_PROFILE");
  ASSERT_EQ(plain.step_profile(), nullptr);
  ASSERT_NE(timed.step_profile(), nullptr);
  for (Engine* e : {&plain, &timed}) {
    tilt(*e, 26.0);
    e->advance(400);
    e->advance_recording();
  }
  for (std::size_t i = 0; i < plain.grains().size(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(plain.grains().x[i][k], timed.grains().x[i][k]) << "grain " << i;
  const StepProfile& p = *timed.step_profile();
  ASSERT_EQ(p.threads.size(), 2u);
  // 400 plain steps in teams; the record step runs outside them.
  for (const auto& t : p.threads) {
    EXPECT_EQ(t.steps, 400);
    EXPECT_GT(t.force, 0.0);
    EXPECT_GT(t.cpu_force, 0.0);
  }
  // Thread 0's pairs reach into thread 1's grains: its halo, which thread 1 moves last.
  EXPECT_GT(p.threads[0].halo_grains, 0);
  EXPECT_EQ(p.threads[0].shared_grains, 0);
  EXPECT_EQ(p.threads[1].halo_grains, 0);
  EXPECT_GT(p.threads[1].shared_grains, 0);
  EXPECT_GT(p.threads[1].cpu_halo, 0.0);
  for (const auto& t : p.threads) EXPECT_GT(t.cpu_rebuild, 0.0);  // every thread takes part in a team's rebuild
  EXPECT_EQ(p.builds, timed.neighbor_builds() - 1);  // all but the constructor's
  EXPECT_GE(p.team_builds, 1);
  EXPECT_LE(p.team_builds, p.builds);
}

// A rebuild inside the team that fails (here: a grain with a non-finite position) ends every
// thread's steps and reaches the caller as the builder's error, not as a crash.
TEST(EngineThreads, FailedRebuildInsideTheTeamIsThrown) {
  const Box box{6.0, 6.0};
  ModelParams m = tu::model(2e4, 0.7, 0.5);
  m.dt = contact_time(2e4, 0.5, 0.7) / 40.0;
  Engine e(pile(5), box, m, tu::options(2, 0.15));
  tilt(e, 26.0);
  e.advance(10);
  EngineState s = e.state();
  std::size_t k = 0;
  while (s.grains.fixed[k]) ++k;
  s.grains.x[k] = Vec3(s.grains.x[k].x(), s.grains.x[k].y(), std::nan(""));
  Engine broken(std::move(s), box, m, tu::options(2, 0.15));
  try {
    broken.advance(700);
    FAIL() << "the rebuild with a non-finite position must fail";
  } catch (const std::runtime_error& x) {
    EXPECT_NE(std::string(x.what()).find("non-finite grain position"), std::string::npos) << x.what();
  }
}
