// Coulomb friction of the tangential part: sticking below μ|F_n|, sliding at exactly μ|F_n|,
// and the work done against friction while sliding.
#include <gtest/gtest.h>

#include "model/law.hpp"

using namespace chute;

namespace {
using FrictionalLaw = Law<LinearSpring, NoDamping, CoulombHistory>;

ContactGeometry driven(double overlap, const Vec3& vt, double dt) {
  ContactGeometry g;
  g.n = Vec3(0, 0, 1);
  g.overlap = overlap;
  g.meff = 0.5;
  g.vn = 0.0;
  g.vt = vt;
  g.dt = dt;
  return g;
}
}  // namespace

TEST(Coulomb, SticksBelowAndSlidesAtExactlyMuFn) {
  const double kn = 1e5, kt = 2.0 / 7.0 * kn, mu = 0.4, dt = 1e-5;
  FrictionalLaw law{LinearSpring{kn}, NoDamping{}, CoulombHistory{kt, 0.0, mu}};
  const Vec3 vt(0.3, 0.4, 0.0);  // |vt| = 0.5
  const auto geo = driven(1e-3, vt, dt);
  const double fn = kn * 1e-3;
  double shear[3] = {0, 0, 0};
  bool slid_once = false;
  int onset = -1;
  for (int s = 0; s < 4000; ++s) {
    const ContactResult r = law.evaluate(geo, ContactHistory{shear});
    const double expected_stick = kt * vt.norm() * dt * (s + 1);
    if (expected_stick <= mu * fn * (1 - 1e-9)) {
      EXPECT_FALSE(r.sliding) << "step " << s;
      EXPECT_NEAR(r.ft.norm(), expected_stick, 1e-9 * fn);
      EXPECT_EQ(r.diss_sliding, 0.0);
    } else if (expected_stick > mu * fn * (1 + 1e-9)) {
      if (onset < 0) onset = s;
      EXPECT_TRUE(r.sliding) << "step " << s;
      EXPECT_NEAR(r.ft.norm(), mu * fn, 1e-12 * mu * fn);
      slid_once = true;
    }
    // The force opposes the drive.
    EXPECT_LT(r.ft.dot(vt), 0.0);
  }
  EXPECT_TRUE(slid_once);
  EXPECT_GT(onset, 0);
}

TEST(Coulomb, WorkAgainstFrictionIsMuFnTimesSlidingDistance) {
  const double kn = 1e5, kt = 2.0 / 7.0 * kn, mu = 0.5, dt = 1e-6;
  FrictionalLaw law{LinearSpring{kn}, NoDamping{}, CoulombHistory{kt, 0.0, mu}};
  const Vec3 vt(0.0, 0.2, 0.0);
  const auto geo = driven(2e-3, vt, dt);
  const double fn = kn * 2e-3;
  double shear[3] = {0, 0, 0};
  double work = 0, diss = 0, distance = 0;
  for (int s = 0; s < 100000; ++s) {
    const ContactResult r = law.evaluate(geo, ContactHistory{shear});
    if (r.sliding) {
      work += -r.ft.dot(vt) * dt;  // work done against the friction force
      distance += vt.norm() * dt;
      diss += r.diss_sliding;
    }
  }
  ASSERT_GT(distance, 0.0);
  EXPECT_NEAR(work, mu * fn * distance, 1e-9 * mu * fn * distance);
  // The spring energy removed by truncation is the same dissipation to O(k_t v dt / μ F_n).
  EXPECT_NEAR(diss, mu * fn * distance, 2e-3 * mu * fn * distance);
}

TEST(Coulomb, HistoryRotatesWithTheContactKeepingItsLength) {
  const double kn = 1e5, kt = 2.0 / 7.0 * kn;
  FrictionalLaw law{LinearSpring{kn}, NoDamping{}, CoulombHistory{kt, 0.0, 0.5}};
  double shear[3] = {1e-4, 0, 0};
  auto geo = driven(1e-3, Vec3::Zero(), 1e-5);
  geo.n = Vec3(1, 0, 1).normalized();  // the contact has rotated by 45° about y
  const ContactResult r = law.evaluate(geo, ContactHistory{shear});
  const Vec3 s(shear[0], shear[1], shear[2]);
  EXPECT_NEAR(s.dot(geo.n), 0.0, 1e-15);
  EXPECT_NEAR(s.norm(), 1e-4, 1e-16);
  EXPECT_NEAR(r.ft.norm(), kt * 1e-4, 1e-12);
}

TEST(Coulomb, FrictionlessCarriesNoHistory) {
  static_assert(Law<LinearSpring, NoDamping, Frictionless>::history_size == 0);
  static_assert(Law<LinearSpring, NoDamping, CoulombHistory>::history_size == 3);
  Law<LinearSpring, NoDamping, Frictionless> law{LinearSpring{1e5}, NoDamping{}, Frictionless{}};
  const ContactResult r = law.evaluate(driven(1e-3, Vec3(1, 0, 0), 1e-5), ContactHistory{});
  EXPECT_EQ(r.ft.norm(), 0.0);
  EXPECT_FALSE(r.sliding);
}
