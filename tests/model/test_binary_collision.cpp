// Head-on binary collisions against the analytical spring–dashpot solution.
#include <gtest/gtest.h>

#include <tuple>

#include "model/contact_time.hpp"
#include "test_util.hpp"

using namespace chute;

namespace {
struct Outcome {
  double e, t_contact;
};

// Two grains approaching along x at relative speed 1, no gravity. Returns the measured
// restitution (relative normal speed after / before) and the time spent touching.
Outcome collide(double k_n, double e_n, double r1, double r2, double n_c, DampingKind d,
                double gamma_hat = 0.0) {
  Grains g;
  g.add(Vec3(5.0, 5.0, 5.0), r1, 1.0, false);
  g.add(Vec3(5.0 + r1 + r2 + 0.05, 5.0, 5.0), r2, 1.0, false);
  g.v[0] = Vec3(0.5, 0, 0);
  g.v[1] = Vec3(-0.5, 0, 0);
  ModelParams m = tu::model(k_n, e_n, 0.5, d);
  m.gamma_n = gamma_hat;
  const double meff = g.m[0] * g.m[1] / (g.m[0] + g.m[1]);
  m.dt = contact_time(k_n, meff, e_n) / n_c;
  Engine e(std::move(g), Box{20.0, 20.0}, m, tu::options());
  e.set_gravity(Vec3::Zero());
  const double v_before = 1.0;
  std::int64_t touching = 0;
  bool started = false;
  for (int s = 0; s < 10000000; ++s) {
    e.advance(1);
    bool t = false;
    for (std::size_t p = 0; p < e.pairs().size(); ++p) t = t || e.pairs().touching[p];
    if (t) { ++touching; started = true; }
    if (started && !t) break;
  }
  const Grains& h = e.grains();
  // Index order may change (sorting); identify grains by id.
  const std::size_t a = h.id[0] == 0 ? 0 : 1, b = 1 - a;
  const double v_after = h.v[b].x() - h.v[a].x();
  return {v_after / v_before, touching * m.dt};
}
}  // namespace

class BinaryCollision : public ::testing::TestWithParam<std::tuple<double, double, double>> {};

TEST_P(BinaryCollision, RestitutionAndContactTimeMatchTheory) {
  const auto [k_n, r1, r2] = GetParam();
  const double e_n = 0.88;
  const Outcome o = collide(k_n, e_n, r1, r2, 500.0, DampingKind::Restitution);
  const double m1 = 4.0 / 3.0 * M_PI * r1 * r1 * r1, m2 = 4.0 / 3.0 * M_PI * r2 * r2 * r2;
  const double tc = contact_time(k_n, m1 * m2 / (m1 + m2), e_n);
  EXPECT_NEAR(o.e, e_n, 0.005 * e_n);
  EXPECT_NEAR(o.t_contact, tc, 0.01 * tc);
}

INSTANTIATE_TEST_SUITE_P(StiffnessAndSize, BinaryCollision,
                         ::testing::Values(std::make_tuple(5.6e4, 0.5, 0.5), std::make_tuple(5.6e6, 0.5, 0.5),
                                           std::make_tuple(5.6e4, 0.45, 0.55), std::make_tuple(5.6e6, 0.45, 0.55),
                                           std::make_tuple(5.6e3, 0.45, 0.5)));

TEST(BinaryCollision, RestitutionHoldsAcrossTargets) {
  for (double e : {0.1, 0.5, 0.99}) {
    const Outcome o = collide(5.6e4, e, 0.5, 0.5, 500.0, DampingKind::Restitution);
    EXPECT_NEAR(o.e, e, 0.005 * e + 1e-4) << "target " << e;
  }
}

TEST(BinaryCollision, PerMassDampingMatchesLammpsForm) {
  // γ_n per unit effective mass: e = exp(-β t_c), β = γ̂/2, t_c = π / sqrt(k/m_eff - β²).
  const double k = 5.6e4, gh = 50.0, r = 0.5;
  const double m = 4.0 / 3.0 * M_PI * r * r * r, meff = m / 2;
  const double beta = gh / 2, w = std::sqrt(k / meff - beta * beta);
  const double tc = M_PI / w, e_expected = std::exp(-beta * tc);
  const Outcome o = collide(k, 0.88, r, r, 500.0, DampingKind::PerMass, gh);
  EXPECT_NEAR(o.e, e_expected, 0.005 * e_expected);
  EXPECT_NEAR(o.t_contact, tc, 0.01 * tc);
}

TEST(BinaryCollision, ElasticWithoutDamping) {
  const Outcome o = collide(5.6e4, 0.88, 0.5, 0.55, 500.0, DampingKind::None);
  EXPECT_NEAR(o.e, 1.0, 1e-3);
}
