// Exact sphere–slab volumes and the volume fraction φ(z) they give.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "measure/block_accumulator.hpp"
#include "measure/profile_estimators.hpp"
#include "measure/profile_sampler.hpp"
#include "measure/slab_volume.hpp"
#include "measure_fixtures.hpp"

namespace chute {
namespace {

TEST(SlabVolume, CapsAndWholeSphere) {
  const double r = 0.55, zc = 2.0;
  EXPECT_EQ(sphere_volume_below(zc, r, zc - r), 0.0);
  EXPECT_EQ(sphere_volume_below(zc, r, zc - 2 * r), 0.0);
  EXPECT_DOUBLE_EQ(sphere_volume_below(zc, r, zc + r), sphere_volume(r));
  EXPECT_DOUBLE_EQ(sphere_volume_below(zc, r, zc + 5), sphere_volume(r));
  // A cap of height h = r/2: π h² (3r - h) / 3.
  const double h = 0.5 * r;
  EXPECT_NEAR(sphere_volume_below(zc, r, zc - r + h), M_PI * h * h * (3 * r - h) / 3, 1e-15);
  // Complement symmetry: the part above zc + a equals the part below zc - a.
  for (double a : {0.1, 0.3, 0.5})
    EXPECT_NEAR(sphere_volume(r) - sphere_volume_below(zc, r, zc + a), sphere_volume_below(zc, r, zc - a), 1e-15);
}

TEST(SlabVolume, MatchesNumericalIntegration) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int t = 0; t < 50; ++t) {
    const double r = 0.45 + 0.1 * (U(rng) + 1), zc = U(rng);
    double a = U(rng), b = U(rng);
    if (a > b) std::swap(a, b);
    // Midpoint rule on the disc areas π (r² - (z - zc)²).
    const int n = 200000;
    double v = 0;
    for (int k = 0; k < n; ++k) {
      const double z = a + (b - a) * (k + 0.5) / n, q = r * r - (z - zc) * (z - zc);
      if (q > 0) v += M_PI * q * (b - a) / n;
    }
    EXPECT_NEAR(sphere_slab_volume(zc, r, a, b), v, 1e-6 * sphere_volume(r));
  }
}

// φ profile from a hand-made snapshot through the real sampler and estimator.
Profiles phi_profile(const testing::SnapFixture& f, const DepthBins& bins) {
  SamplerOptions so;
  so.bins = bins;
  so.n_hist = 0;
  ProfileSample sample;
  sample_profiles(f.snap(), so, sample);
  ProfileSums s;
  s.channels = sample.channels;
  s.nbins = sample.nbins;
  s.bins = sample.bins;
  s.globals = sample.globals;
  s.samples = 1;
  EstimatorContext c;
  c.bins = bins;
  c.area = f.box.lx * f.box.ly;
  c.n_hist = 0;
  return estimate_profiles(s, c).prof;
}

TEST(SlabVolume, SphereOnABinEdgeIsSharedExactly) {
  testing::SnapFixture f;
  f.box = Box{4.0, 4.0};
  const double r = 0.5;
  f.add(1.0, 1.0, 1.0, r);  // centre exactly on the edge between bins [0.75,1) and [1,1.25)
  const DepthBins bins = DepthBins::make(0.25, 0.0);
  const Profiles p = phi_profile(f, bins);
  const double area = 16.0, w = 0.25;
  const int below = bins.index(0.999), above = bins.index(1.001);
  ASSERT_EQ(above, below + 1);
  // Mirror bins about the edge hold equal volumes; the two bins next to it hold the same.
  for (int d = 0; d < 2; ++d)
    EXPECT_NEAR(p.phi[below - d], p.phi[above + d], 1e-15);
  double total = 0;
  for (double x : p.phi) total += x * area * w;
  EXPECT_NEAR(total, sphere_volume(r), 1e-14);
  // Bins below the edge together hold exactly half the sphere.
  double lower = 0;
  for (int k = 0; k <= below; ++k) lower += p.phi[k] * area * w;
  EXPECT_NEAR(lower, 0.5 * sphere_volume(r), 1e-15);
}

TEST(SlabVolume, SimpleCubicCrystalGivesItsPackingFraction) {
  // Spacing a, radius r: φ = (4/3)π r³ / a³. Bins one lattice spacing wide hold exactly one
  // sphere volume per column whatever the crystal's offset from the bin edges.
  const double a = 1.0, r = 0.45;
  testing::SnapFixture f;
  f.box = Box{5 * a, 5 * a};
  const double z0 = 0.3137;  // arbitrary offset of the first layer
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 8; ++k) f.add((i + 0.5) * a, (j + 0.5) * a, z0 + k * a, r);
  const DepthBins bins = DepthBins::make(a, 0.0);
  const Profiles p = phi_profile(f, bins);
  const double phi = sphere_volume(r) / (a * a * a);
  for (int k = 1; k < 7; ++k) EXPECT_NEAR(p.phi[k], phi, 1e-13) << "bin " << k;
}

TEST(SlabVolume, FccCrystalGivesItsPackingFraction) {
  // Cubic cell a with touching spheres r = a / (2√2): φ = π / (3√2). (001) layers are a/2
  // apart with two spheres per a², so bins a/2 wide hold exactly φ.
  const double a = 1.5, r = a / (2 * std::sqrt(2.0));
  testing::SnapFixture f;
  const int n = 4;
  f.box = Box{n * a, n * a};
  const double z0 = 0.77;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < 6; ++k) {
        const double x = i * a, y = j * a, z = z0 + k * a;
        f.add(x, y, z, r);
        f.add(x + a / 2, y + a / 2, z, r);
        f.add(x + a / 2, y, z + a / 2, r);
        f.add(x, y + a / 2, z + a / 2, r);
      }
  const DepthBins bins = DepthBins::make(a / 2, 0.0);
  const Profiles p = phi_profile(f, bins);
  for (int k = 3; k < 11; ++k) EXPECT_NEAR(p.phi[k], M_PI / (3 * std::sqrt(2.0)), 1e-12) << "bin " << k;
}

TEST(SlabVolume, HalfFilledTopBin) {
  // One square layer (spacing 1) of spheres r = 0.5 with centres at z = 2.0; the top bin
  // [2.25, 2.5) holds the caps between heights 0.25 and 0.5 above the centres.
  testing::SnapFixture f;
  f.box = Box{4.0, 4.0};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) f.add(i + 0.5, j + 0.5, 2.0, 0.5);
  const DepthBins bins = DepthBins::make(0.25, 0.0);
  const Profiles p = phi_profile(f, bins);
  const int top = bins.index(2.3);
  ASSERT_EQ(static_cast<int>(p.phi.size()), top + 1);  // nothing above the grains' tops
  const double cap = M_PI * 0.25 * 0.25 * (3 * 0.5 - 0.25) / 3;  // cap of height 0.25
  EXPECT_NEAR(p.phi[top], cap / 0.25, 1e-14);  // one sphere per unit area
  // The two middle bins hold the rest of the upper half: (V/2 - cap) each split equally.
  EXPECT_NEAR(p.phi[top - 1], (sphere_volume(0.5) / 2 - cap) / 0.25, 1e-14);
  EXPECT_NEAR(p.phi[top - 1], p.phi[top - 2], 1e-14);
}

TEST(SlabVolume, BaseGrainsCountInPhiNotInPhiFlow) {
  testing::SnapFixture f;
  f.box = Box{4.0, 4.0};
  f.add(1, 1, 0.5, 0.5, true);
  f.add(3, 3, 0.5, 0.5, false);
  const DepthBins bins = DepthBins::make(1.0, 0.0);
  const Profiles p = phi_profile(f, bins);
  EXPECT_NEAR(p.phi[0], 2 * sphere_volume(0.5) / 16, 1e-15);
  EXPECT_NEAR(p.phi_flow[0], sphere_volume(0.5) / 16, 1e-15);
}

}  // namespace
}  // namespace chute
