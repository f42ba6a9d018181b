// Tangential history survives neighbour-list rebuilds, re-sorting and periodic wraps.
#include <gtest/gtest.h>

#include "engine/force_kernel.hpp"
#include "model/contact_time.hpp"
#include "model/law.hpp"
#include "test_util.hpp"

using namespace chute;

namespace {
using FrictionalLaw = Law<LinearSpring, NoDamping, CoulombHistory>;
const FrictionalLaw kLaw{LinearSpring{1e4}, NoDamping{}, CoulombHistory{1e4 * 2 / 7.0, 0.0, 10.0}};

// Evaluates forces without advancing the history (as at a setup step).
void evaluate(Grains& g, const Box& box, PairList& L, bool update) {
  ForceBuffers buf;
  EnergyTally t;
  compute_forces<FrictionalLaw, false>(g, box, L, kLaw, Vec3::Zero(), 1e-4, 1, update, buf, t, nullptr,
                                       nullptr);
}

Vec3 force_on_id(const Grains& g, int id) {
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g.id[i] == id) return g.f[i];
  return Vec3::Constant(NAN);
}
}  // namespace

class HistoryCarried : public ::testing::TestWithParam<Vec3> {};

TEST_P(HistoryCarried, SameForceAfterRebuildWrapAndResort) {
  const Box box{8.0, 8.0};
  Grains g;
  // Two overlapping grains on a diagonal near the corner of the box, plus bystanders so that
  // re-sorting shuffles indices, sheared past each other (positions held, velocities set).
  g.add(Vec3(7.6, 7.7, 2.0), 0.5, 1.9, false);
  g.add(Vec3(7.6, 7.7, 2.0) + 0.995 * Vec3(0.6, 0.0, 0.8), 0.5, 1.9, false);
  for (int k = 0; k < 12; ++k) g.add(Vec3(0.6 * k + 0.3, 0.5 + 0.6 * k, 5.0 + (k % 3)), 0.5, 1.9, false);
  g.v[0] = Vec3(0.0, 0.3, 0.0);
  g.v[1] = Vec3(0.0, -0.3, 0.0);
  NeighborOptions opt;
  opt.skin = 0.3;
  NeighborBuilder nb(opt);
  PairList L;
  L.history_size = 3;
  nb.build(g, box, L);
  for (int s = 0; s < 50; ++s) evaluate(g, box, L, true);  // build up δ_t
  evaluate(g, box, L, false);
  const Vec3 f0 = force_on_id(g, 0), f1 = force_on_id(g, 1);
  ASSERT_LT(f0.y(), -1e-3);  // a real tangential force opposes grain 0's motion (+y)
  // Move everything by the same shift (across the periodic corner) and rebuild.
  for (std::size_t i = 0; i < g.size(); ++i) g.x[i] += GetParam();
  nb.build(g, box, L);
  evaluate(g, box, L, false);
  EXPECT_NEAR((force_on_id(g, 0) - f0).norm(), 0.0, 1e-9 * f0.norm());
  EXPECT_NEAR((force_on_id(g, 1) - f1).norm(), 0.0, 1e-9 * f1.norm());
}

INSTANTIATE_TEST_SUITE_P(Shifts, HistoryCarried,
                         ::testing::Values(Vec3(0.0, 0.0, 0.0), Vec3(0.5, 0.4, 0.0), Vec3(-7.7, 0.2, 0.0),
                                           Vec3(3.1, -7.9, 0.0), Vec3(0.35, 0.0, 0.0)));

TEST(History, ClearedWhenTheContactOpens) {
  Grains g;
  g.add(Vec3(4, 4, 2), 0.5, 1.9, false);
  g.add(Vec3(4, 4, 2.999), 0.5, 1.9, false);
  g.v[0] = Vec3(0.01, 0, -0.2);
  g.v[1] = Vec3(-0.01, 0, 0.2);  // separating
  ModelParams m = tu::model(1e4, 0.9, 0.5);
  m.dt = contact_time(1e4, 0.5, 0.9) / 100.0;
  Engine e(std::move(g), Box{8.0, 8.0}, m, tu::options());
  e.set_gravity(Vec3::Zero());
  e.advance(200);
  ASSERT_GT(e.pairs().size(), 0u);
  for (std::size_t p = 0; p < e.pairs().size(); ++p) {
    EXPECT_EQ(e.pairs().touching[p], 0);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(e.pairs().history[3 * p + k], 0.0);
  }
}
