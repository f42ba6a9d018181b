// Energy: conserved without damping or friction; balanced by the dissipation tallies with them.
#include <gtest/gtest.h>

#include "model/contact_time.hpp"
#include "test_util.hpp"

using namespace chute;

namespace {
double total_energy(Engine& e) {
  e.advance_recording();  // one step that also measures the stored elastic energy
  return kinetic_energy(e.grains()) + rotational_energy(e.grains()) + e.elastic_energy();
}
}  // namespace

TEST(Energy, ConservedWithoutDampingOrFriction) {
  Grains g = tu::random_gas(120, 7.0, 7.0, 7.0, 1.0, 3);
  ModelParams m = tu::model(1e4, 1.0, 0.0, DampingKind::None);
  m.dt = contact_time(1e4, 0.5, 1.0) / 100.0;
  Engine e(std::move(g), Box{7.0, 7.0}, m, tu::options());
  e.set_gravity(Vec3::Zero());
  // Confine z with a pair of heavy walls? No: a free gas in z simply spreads; energy still holds.
  const double e0 = total_energy(e);
  double worst = 0;
  for (int k = 0; k < 100; ++k) {
    e.advance(999);
    worst = std::max(worst, std::fabs(total_energy(e) - e0) / e0);
  }
  EXPECT_GE(e.step(), 100000);
  EXPECT_LT(worst, 1e-4);
  EXPECT_EQ(e.energy().diss_normal, 0.0);
  EXPECT_EQ(e.energy().diss_sliding, 0.0);
}

TEST(Energy, DissipationTalliesCloseTheBalance) {
  // With damping and friction, the energy lost equals what the force law says it dissipated.
  Grains g = tu::random_gas(120, 7.0, 7.0, 7.0, 1.0, 5);
  ModelParams m = tu::model(1e4, 0.7, 0.5);
  m.dt = contact_time(1e4, 0.5, 0.7) / 100.0;
  Engine e(std::move(g), Box{7.0, 7.0}, m, tu::options());
  e.set_gravity(Vec3::Zero());
  const double e0 = total_energy(e);
  const EnergyTally t0 = e.energy();
  e.advance(20000);
  const double e1 = total_energy(e);
  const EnergyTally& t1 = e.energy();
  const double lost = (t1.diss_normal - t0.diss_normal) + (t1.diss_sliding - t0.diss_sliding) +
                      (t1.diss_tangential - t0.diss_tangential);
  ASSERT_GT(e0 - e1, 0.05 * e0);  // something was dissipated
  EXPECT_GT(t1.diss_sliding - t0.diss_sliding, 0.0);
  EXPECT_NEAR(e0 - e1, lost, 0.01 * (e0 - e1));
}
