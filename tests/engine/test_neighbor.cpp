// The cell/Verlet pair list against a brute-force search, periodic images included.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "engine/pair_list.hpp"
#include "test_util.hpp"

using namespace chute;

namespace {
using IdPair = std::pair<int, int>;

std::set<IdPair> as_id_pairs(const Grains& g, const PairList& L) {
  std::set<IdPair> s;
  for (std::size_t i = 0; i + 1 < L.start.size(); ++i)
    for (auto p = L.start[i]; p < L.start[i + 1]; ++p) {
      const int a = g.id[i], b = g.id[L.j[p]];
      EXPECT_TRUE(s.insert({std::min(a, b), std::max(a, b)}).second) << "pair listed twice";
    }
  return s;
}

// Random configuration with overlaps allowed and some fixed grains, positions anywhere
// (also outside the box, to exercise wrapping).
Grains random_config(std::size_t n, const Box& box, double lz, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Grains g;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 p((1.4 * u(rng) - 0.2) * box.lx, (1.4 * u(rng) - 0.2) * box.ly, lz * u(rng));
    g.add(p, 0.45 + 0.1 * u(rng), 1.9, u(rng) < 0.2);
  }
  return g;
}
}  // namespace

class NeighborVsBruteForce : public ::testing::TestWithParam<std::tuple<double, double, int>> {};

TEST_P(NeighborVsBruteForce, SamePairsAndCorrectImages) {
  const auto [lx, ly, threads] = GetParam();
  const Box box{lx, ly};
  for (unsigned seed = 1; seed <= 4; ++seed) {
    Grains g = random_config(static_cast<std::size_t>(0.9 * lx * ly * 4), box, 4.0, seed);
    NeighborOptions opt;
    opt.skin = 0.25;
    opt.threads = threads;
    opt.sort = seed % 2 == 0;
    NeighborBuilder nb(opt);
    PairList L;
    nb.build(g, box, L);  // wraps positions and maybe reorders grains
    const auto brute = brute_force_pairs(g, box, opt.skin);
    std::set<IdPair> expected;
    for (auto [i, j] : brute) expected.insert({std::min(g.id[i], g.id[j]), std::max(g.id[i], g.id[j])});
    EXPECT_EQ(as_id_pairs(g, L), expected) << "seed " << seed;
    // The stored image is the minimum image.
    for (std::size_t i = 0; i + 1 < L.start.size(); ++i)
      for (auto p = L.start[i]; p < L.start[i + 1]; ++p) {
        const auto j = L.j[p];
        const Vec3 d = g.x[i] - (g.x[j] + Vec3(L.sx[p] * box.lx, L.sy[p] * box.ly, 0));
        const Vec3 mi = box.min_image(g.x[i] - g.x[j]);
        EXPECT_NEAR((d - mi).norm(), 0.0, 1e-12);
      }
    // All positions are inside the box after a build.
    for (std::size_t i = 0; i < g.size(); ++i) {
      EXPECT_GE(g.x[i].x(), 0.0);
      EXPECT_LT(g.x[i].x(), box.lx);
      EXPECT_GE(g.x[i].y(), 0.0);
      EXPECT_LT(g.x[i].y(), box.ly);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Boxes, NeighborVsBruteForce,
                         ::testing::Values(std::make_tuple(6.0, 6.0, 1), std::make_tuple(9.3, 7.1, 2),
                                           std::make_tuple(4.2, 12.0, 1), std::make_tuple(12.65, 10.0, 2)));

TEST(Neighbor, ImageCountersTrackWraps) {
  const Box box{6.0, 6.0};
  Grains g;
  g.add(Vec3(6.0 + 6.0 + 1.0, -6.0 - 1.0, 1.0), 0.5, 1.9, false);  // two boxes right, two down
  g.add(Vec3(3.0, 3.0, 1.0), 0.5, 1.9, false);
  NeighborBuilder nb(NeighborOptions{});
  PairList L;
  nb.build(g, box, L);
  const std::size_t a = g.id[0] == 0 ? 0 : 1;
  EXPECT_EQ(g.image_x[a], 2);
  EXPECT_EQ(g.image_y[a], -2);
  EXPECT_NEAR(g.x[a].x(), 1.0, 1e-12);
  EXPECT_NEAR(g.x[a].y(), 5.0, 1e-12);
}

TEST(Neighbor, TooSmallBoxIsRefused) {
  Grains g;
  g.add(Vec3(1, 1, 1), 0.5, 1.9, false);
  NeighborBuilder nb(NeighborOptions{});
  PairList L;
  // The cut is 2 r_max + skin = 1.2 d: a 2.5 d wide box holds two cells across, not the three
  // the minimum-image search needs. The message names the box and the cell size.
  try {
    nb.build(g, Box{2.5, 10.0}, L);
    FAIL() << "a box narrower than three neighbour cells was accepted";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("box (2.500000 x 10.000000) is smaller than three neighbour cells of 1.200000"), std::string::npos)
        << m;
  }
  EXPECT_EQ(L.size(), 0u);  // nothing was built
  // Three cells across in both directions are enough.
  EXPECT_NO_THROW(nb.build(g, Box{4.0, 4.0}, L));
}
