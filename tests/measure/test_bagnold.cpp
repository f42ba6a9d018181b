// The Bagnold fit (paper Eq. 2) on synthetic profiles.
#include <gtest/gtest.h>

#include <random>

#include "measure/bagnold.hpp"
#include "measure/depth_average.hpp"

namespace chute {
namespace {

TEST(Bagnold, ExactProfileGivesAAndPerfectFit) {
  const double A = 0.23, H = 18.5;
  std::vector<double> z, v;
  for (double x = 0.125; x < 25; x += 0.25) {
    z.push_back(x);
    v.push_back(x < H ? bagnold_profile(A, H, x) : NAN);
  }
  const BagnoldFit f = bagnold_fit(z, v, H);
  EXPECT_NEAR(f.A, A, 1e-12);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  EXPECT_EQ(f.points, 74);
}

TEST(Bagnold, RecoversAFromANoisyProfile) {
  // Noise of 0.1 sqrt(gd) on a profile reaching ~19: A's least-squares error is
  // σ / sqrt(Σ f²) ≈ 1e-4; allow 5 of those.
  const double A = 0.17, H = 20.0, sigma = 0.1;
  std::mt19937_64 rng(2);
  std::normal_distribution<double> N(0.0, sigma);
  std::vector<double> z, v;
  double sff = 0;
  for (double x = 0.125; x < H; x += 0.25) {
    z.push_back(x);
    v.push_back(bagnold_profile(A, H, x) + N(rng));
    const double f = bagnold_profile(1.0, H, x);
    sff += f * f;
  }
  const BagnoldFit f = bagnold_fit(z, v, H);
  EXPECT_NEAR(f.A, A, 5 * sigma / std::sqrt(sff));
  EXPECT_GT(f.r2, 0.999);
}

TEST(Bagnold, LinearProfileFitsWorse) {
  // A linear profile (thin flows, near the threshold) is not Bagnold: r² visibly below 1.
  std::vector<double> z, v;
  for (double x = 0.125; x < 10; x += 0.25) {
    z.push_back(x);
    v.push_back(0.3 * x);
  }
  const BagnoldFit f = bagnold_fit(z, v, 10.0);
  EXPECT_LT(f.r2, 0.98);  // 0.967 here, against > 0.999 for a noisy Bagnold profile
  EXPECT_GT(f.A, 0.0);
}

TEST(Bagnold, NoHeightNoFit) {
  EXPECT_TRUE(std::isnan(bagnold_fit({1.0, 2.0}, {1.0, 2.0}, NAN).A));
  EXPECT_TRUE(std::isnan(bagnold_fit({1.0}, {1.0}, 5.0).A));
}

TEST(DepthAverage, IntervalAverageWeightsPartialBins) {
  const DepthBins b = DepthBins::make(0.5, 1.0);  // bins from -1: [-1,-0.5), ..., [0,0.5), ...
  std::vector<double> v = {9, 9, 1, 2, 3, 4};      // bins centred -0.75, -0.25, 0.25, 0.75, ...
  // Over [0, 1.25]: bins [0,.5) (1) and [.5,1) (2) fully, half of [1,1.5) (3).
  EXPECT_NEAR(interval_average(b, v, 0.0, 1.25), (0.5 * 1 + 0.5 * 2 + 0.25 * 3) / 1.25, 1e-15);
  v[3] = NAN;  // a bin without data is left out
  EXPECT_NEAR(interval_average(b, v, 0.0, 1.0), 1.0, 1e-15);
}

TEST(DepthAverage, SurfaceHeightAndMaximum) {
  const DepthBins b = DepthBins::make(1.0, 0.0);
  const std::vector<double> phi = {0.6, 0.6, 0.6, 0.4, 0.1, 0.0};
  // 0.3 is crossed between centres 3.5 (0.4) and 4.5 (0.1): at 3.5 + 1/3.
  EXPECT_NEAR(surface_height(b, phi, 0.3), 3.5 + 1.0 / 3.0, 1e-12);
  // Quantile: total volume 2.3 d; half is 1.15, reached in bin 1 at 1 + 0.55/0.6.
  EXPECT_NEAR(volume_quantile(b, phi, 0.5), 1.0 + 0.55 / 0.6, 1e-12);
  double z, m;
  const std::vector<double> T = {1.0, 2.0, 3.0, 2.0, 1.0, 5.0};
  interval_maximum(b, T, 0.0, 4.0, &z, &m);  // the 5.0 at z = 5.5 is outside the search
  EXPECT_NEAR(z, 2.5, 1e-12);
  EXPECT_NEAR(m, 3.0, 1e-12);
  const std::vector<double> T2 = {1.0, 3.0, 2.0};  // parabola through (0.5,1),(1.5,3),(2.5,2)
  interval_maximum(b, T2, 0.0, 3.0, &z, &m);
  EXPECT_NEAR(z, 1.5 + 0.5 * (1.0 - 2.0) / (1.0 - 6.0 + 2.0), 1e-12);
}

}  // namespace
}  // namespace chute
