// The threads' split of the grains (force_prepare): contiguous ranges that cover every grain,
// balanced on the estimated cost, and placed where a thread's halo is small (at the start of
// a cell layer rather than inside one, where the periodic y wrap makes the halo reach through
// most of the next layer).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/force_kernel.hpp"
#include "test_util.hpp"

using namespace chute;

namespace {

struct Bed {
  Grains g;
  Box box{10.0, 10.0};
  PairList list;
  NeighborOptions opt;
};

// A random bed, 10 x 10 d, 14 d high (900 grains) unless told, sorted by cell; cell layers are 2 r_max + skin
// thick (1.3 d).
Bed bed(unsigned seed, double height = 14.0, std::size_t grains = 900) {
  Bed s;
  s.g = tu::random_gas(grains, s.box.lx, s.box.ly, height, 0.1, seed);
  s.opt.skin = 0.2;
  NeighborBuilder nb(s.opt);
  nb.build(s.g, s.box, s.list);
  return s;
}

// The halo of a split at e: grains [e, hi) that rows below e reach.
std::size_t halo_at(const PairList& list, std::size_t e) {
  std::size_t hi = e;
  for (std::size_t i = 0; i < e; ++i)
    for (auto p = list.start[i]; p < list.start[i + 1]; ++p) hi = std::max(hi, static_cast<std::size_t>(list.j[p]) + 1);
  return hi - e;
}

// The grains' cell layer (z slowest in the sort, so it never decreases along the grains).
std::vector<int> layers(const Grains& g, double skin) {
  double rmax = 0, zmin = 1e300;
  for (std::size_t i = 0; i < g.size(); ++i) {
    rmax = std::max(rmax, g.r[i]);
    zmin = std::min(zmin, g.x[i].z());
  }
  std::vector<int> l(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) l[i] = static_cast<int>((g.x[i].z() - zmin) / (2 * rmax + skin));
  return l;
}

}  // namespace

TEST(ThreadSplit, CoversEveryGrainInContiguousBalancedRanges) {
  Bed s = bed(3, 40.0, 2400);
  const std::size_t n = s.g.size();
  ASSERT_GT(n, 2000u);
  for (int threads : {2, 3, 4, 8, 16}) {
    ForceBuffers buf;
    force_prepare(s.g, s.list, s.box, threads, buf);
    std::vector<double> est;  // each thread's estimated cost: its grains, its halo, its share of the one below
    std::size_t at = 0, reach = 0;
    for (int t = 0; t < threads; ++t) {
      const ThreadScratch& S = buf.th[t];
      ASSERT_EQ(S.begin, at) << threads << " threads, thread " << t;
      ASSERT_GT(S.end, S.begin) << threads << " threads, thread " << t;
      at = S.end;
      // Each thread's halo is where its pairs reach, as the step loop uses it.
      EXPECT_EQ(S.hi - S.end, std::min(halo_at(s.list, S.end), n - S.end)) << threads << " threads, thread " << t;
      const std::size_t shared = std::min(S.end, std::max(S.begin, reach)) - S.begin;
      est.push_back(double(buf.cost[S.end] - buf.cost[S.begin]) + SplitWeights::halo_below * double(S.hi - S.end) +
                    SplitWeights::halo_above * double(shared));
      reach = std::max(reach, S.hi);
    }
    EXPECT_EQ(at, n) << threads << " threads";
    // Balanced to within what a cell layer's grains cost (a split prefers a layer's start):
    // a layer here holds about 1/30 of the grains.
    const double mean = std::accumulate(est.begin(), est.end(), 0.0) / threads;
    const double most = *std::max_element(est.begin(), est.end());
    EXPECT_LT(most, mean + 0.06 * buf.cost[n]) << threads << " threads: the costliest " << most << ", mean " << mean;
  }
}

// A split at the start of a cell layer makes a one-layer halo; one inside a layer, through the
// periodic y wrap, the rest of that layer and most of the next. The two-thread split is the one
// with the least estimated cost of its costlier thread, halo costs included: no worse than the
// plain split (the grains' costs alone balanced) nor than any layer's start near it.
TEST(ThreadSplit, TwoThreadsWeighTheHaloAgainstTheBalance) {
  for (unsigned seed : {7u, 8u, 9u}) {
    Bed s = bed(seed);
    const std::size_t n = s.g.size();
    const std::vector<int> layer = layers(s.g, s.opt.skin);
    ASSERT_TRUE(std::is_sorted(layer.begin(), layer.end()));
    ForceBuffers buf;
    force_prepare(s.g, s.list, s.box, 2, buf);
    const std::int64_t* C = buf.cost.data();
    auto costlier = [&](std::size_t e) {
      const auto h = static_cast<std::int64_t>(halo_at(s.list, e));
      return std::max(C[e] + SplitWeights::halo_below * h, C[n] - C[e] + SplitWeights::halo_above * h);
    };
    const std::size_t plain = std::lower_bound(C, C + n + 1, C[n] / 2) - C;
    const std::size_t e = buf.th[0].end;
    EXPECT_LE(costlier(e), costlier(plain)) << "seed " << seed;
    int starts = 0;
    for (std::size_t k = 1; k < n; ++k) {
      if (layer[k - 1] == layer[k] || std::abs(layer[k] - layer[plain]) > 2) continue;
      ++starts;
      const auto in_layer = std::count(layer.begin(), layer.end(), layer[k]);
      EXPECT_LE(halo_at(s.list, k), static_cast<std::size_t>(in_layer)) << "seed " << seed << ", layer " << layer[k];
      EXPECT_LE(costlier(e), costlier(k)) << "seed " << seed << ", layer " << layer[k];
    }
    EXPECT_GE(starts, 4) << "seed " << seed;
    if (layer[plain - 1] == layer[plain]) {  // inside a layer: the halo reaches into the next one
      EXPECT_GT(halo_at(s.list, plain), static_cast<std::size_t>(std::count(layer.begin(), layer.end(), layer[plain])))
          << "seed " << seed;
    }
  }
}
