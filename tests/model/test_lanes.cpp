// The kernel's pack loads (model/lanes.hpp): a pack of 3-vectors by loads and a transposition
// must hold exactly what a lane-by-lane read holds, lane for lane and component for component,
// including the array's last vector (the masked load reads no further).
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "model/lanes.hpp"

namespace chute {
namespace {

TEST(PackLoads, GatherXyzHoldsEachLanesVectorInLaneOrder) {
  constexpr std::size_t W = Pack::size();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  // Exactly sized, so that a read past the last vector would leave the allocation.
  std::vector<Vec3> a(37);
  for (auto& v : a) v = Vec3(u(rng), u(rng), u(rng));
  std::uniform_int_distribution<std::int32_t> pick(0, static_cast<std::int32_t>(a.size()) - 1);
  for (int trial = 0; trial < 200; ++trial) {
    alignas(64) std::int32_t idx[W];
    for (std::size_t l = 0; l < W; ++l) idx[l] = pick(rng);
    idx[trial % W] = static_cast<std::int32_t>(a.size()) - 1;  // the last vector in some lane
    const Vec3T<Pack> p = gather_xyz(a.data()->data(), idx);
    for (std::size_t l = 0; l < W; ++l)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(p[c][l], a[idx[l]][c]) << "lane " << l << " component " << c;
  }
}

TEST(PackLoads, GatherXyzOfRepeatedAndNeighbouringIndices) {
  // The kernel's i lanes repeat a grain (one row's pairs) and its j lanes are neighbours.
  constexpr std::size_t W = Pack::size();
  std::vector<Vec3> a(W + 4);
  for (std::size_t k = 0; k < a.size(); ++k) a[k] = Vec3(k + 0.25, -double(k), 1000.0 + k);
  alignas(64) std::int32_t same[W], next[W];
  for (std::size_t l = 0; l < W; ++l) {
    same[l] = 3;
    next[l] = static_cast<std::int32_t>(l + 1);
  }
  const Vec3T<Pack> s = gather_xyz(a.data()->data(), same), n = gather_xyz(a.data()->data(), next);
  for (std::size_t l = 0; l < W; ++l) {
    EXPECT_EQ(s.x()[l], 3.25);
    EXPECT_EQ(s.z()[l], 1003.0);
    EXPECT_EQ(n.x()[l], l + 1.25);
    EXPECT_EQ(n.y()[l], -double(l + 1));
    EXPECT_EQ(n.z()[l], 1001.0 + l);
  }
}

}  // namespace
}  // namespace chute
