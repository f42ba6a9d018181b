// Velocity, temperature, coordination and sliding-fraction profiles from hand-built
// snapshots with known answers; time averaging, block errors and checkpoints.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "measure/profile_observer.hpp"
#include "measure/profile_sampler.hpp"
#include "measure/timeseries_observer.hpp"
#include "measure_fixtures.hpp"

namespace chute {
namespace {

using testing::SnapFixture;

ProfileSums sums_of(const std::vector<ProfileSample>& samples) {
  ProfileSums s;
  s.globals.assign(glob::Count, 0.0);
  for (const auto& x : samples) {
    ProfileSums one;
    one.channels = x.channels;
    one.nbins = x.nbins;
    one.bins = x.bins;
    one.globals = x.globals;
    one.samples = 1;
    s.add(one);
  }
  return s;
}

EstimatorContext context(const SnapFixture& f, const DepthBins& b, int n_hist = 0) {
  EstimatorContext c;
  c.bins = b;
  c.area = f.box.lx * f.box.ly;
  c.rho = f.rho;
  c.n_hist = n_hist;
  c.mu = f.model.mu;
  return c;
}

Profiles profiles_of(const SnapFixture& f, const DepthBins& b, bool contacts = false) {
  SamplerOptions so;
  so.bins = b;
  so.n_hist = 0;
  ProfileSample x;
  sample_profiles(f.snap(contacts), so, x);
  return estimate_profiles(sums_of({x}), context(f, b)).prof;
}

// One grain in one depth bin, sampled with the sampler's defaults but no histograms: the
// smallest set-up for time averages and block statistics of a known velocity series.
struct OneGrainOneBin {
  SnapFixture f;
  std::size_t a;
  SamplerOptions so;
  OneGrainOneBin() {
    f.box = Box{4.0, 4.0};
    a = f.add(1, 1, 0.5, 0.5);
    so.bins = DepthBins::make(1.0, 0.0);
    so.n_hist = 0;
  }
  // A sample with the grain moving at (vx, 0, 0).
  ProfileSample sample(double vx) {
    f.g.v[a] = Vec3(vx, 0, 0);
    ProfileSample x;
    sample_profiles(f.snap(), so, x);
    return x;
  }
};

// Layers of grains with centres at the bin centres z_k = (k + 0.5) w.
SnapFixture sheared_layers(int layers, int per_side, double w, double shear) {
  SnapFixture f;
  f.box = Box{double(per_side), double(per_side)};
  for (int k = 0; k < layers; ++k)
    for (int i = 0; i < per_side; ++i)
      for (int j = 0; j < per_side; ++j) {
        const double z = (k + 0.5) * w;
        const auto g = f.add(i + 0.5, j + 0.5, z, 0.5);
        f.g.v[g] = Vec3(shear * z, 0, 0);
      }
  return f;
}

TEST(Profiles, UniformShearGivesExactVelocityAndZeroTemperature) {
  const double w = 1.0, shear = 0.7;
  const SnapFixture f = sheared_layers(6, 4, w, shear);
  const Profiles p = profiles_of(f, DepthBins::make(w, 0.0));
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(p.vx[k], shear * (k + 0.5) * w, 1e-14);
    EXPECT_EQ(p.vy[k], 0.0);
    EXPECT_EQ(p.vz[k], 0.0);
    EXPECT_NEAR(p.T[k], 0.0, 1e-14);
    EXPECT_EQ(p.n_grains[k], 16.0);
  }
}

TEST(Profiles, KnownVelocityNoiseGivesThatTemperature) {
  // Each grain of a bin gets the mean velocity plus ±σ√3 along one axis, the six choices
  // equally often: every component has variance σ², so T = σ² exactly (Eq. 1).
  const double w = 1.0, shear = 0.7, sigma = 0.3;
  SnapFixture f = sheared_layers(4, 6, w, shear);
  const Vec3 kicks[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (std::size_t g = 0; g < f.g.size(); ++g) f.g.v[g] += sigma * std::sqrt(3.0) * kicks[g % 6];
  const Profiles p = profiles_of(f, DepthBins::make(w, 0.0));
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(p.vx[k], shear * (k + 0.5), 1e-14);
    EXPECT_NEAR(p.T[k], sigma * sigma, 1e-14);
  }
}

TEST(Profiles, GaussianNoiseTemperatureWithinItsStatisticalError) {
  const double sigma = 0.2;
  SnapFixture f = sheared_layers(2, 60, 1.0, 0.0);  // 3600 grains per bin
  std::mt19937_64 rng(11);
  std::normal_distribution<double> N(0.0, sigma);
  for (auto& v : f.g.v) v += Vec3(N(rng), N(rng), N(rng));
  const Profiles p = profiles_of(f, DepthBins::make(1.0, 0.0));
  // The sample variance of 3 × 3600 values has relative error sqrt(2 / 10800) ≈ 1.4 %.
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(p.T[k], sigma * sigma, 4 * 0.014 * sigma * sigma);
}

TEST(Profiles, VelocityIsMassWeightedAndTemperatureUsesTheSameWeights) {
  SnapFixture f;
  f.box = Box{4.0, 4.0};
  const auto a = f.add(1, 1, 0.5, 0.5), b = f.add(3, 3, 0.5, 0.4);
  f.g.v[a] = Vec3(1.0, 0, 0);
  f.g.v[b] = Vec3(2.0, 0, 0);
  const double ma = f.g.m[a], mb = f.g.m[b];
  const Profiles p = profiles_of(f, DepthBins::make(1.0, 0.0));
  const double V = (ma * 1.0 + mb * 2.0) / (ma + mb);
  EXPECT_NEAR(p.vx[0], V, 1e-14);
  const double var = (ma * (1 - V) * (1 - V) + mb * (2 - V) * (2 - V)) / (ma + mb);
  EXPECT_NEAR(p.T[0], var / 3.0, 1e-14);
}

TEST(Profiles, TemperatureAveragesOverSamplesAsEquationOne) {
  // Two samples of one grain at v = 1 and v = 3: ⟨v⟩ = 2, ⟨v²⟩ - ⟨v⟩² = 1, T = 1/3.
  OneGrainOneBin g;
  const std::vector<ProfileSample> xs = {g.sample(1.0), g.sample(3.0)};
  const Profiles p = estimate_profiles(sums_of(xs), context(g.f, g.so.bins)).prof;
  EXPECT_NEAR(p.vx[0], 2.0, 1e-15);
  EXPECT_NEAR(p.T[0], 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(p.n_grains[0], 1.0, 1e-15);
}

ContactRecord contact(int i, int j, double zpoint, bool sliding) {
  ContactRecord c{};
  c.i = i;
  c.j = j;
  c.sliding = sliding;
  c.point = Vec3(0, 0, zpoint);
  c.n = Vec3(0, 0, 1);
  c.fn = 1.0;
  return c;
}

TEST(Profiles, ConstructedContactsGiveExactChiAndZc) {
  // Bins 1 d wide. Flowing grains 0,1 in bin 1 (z = 1.5), grain 2 in bin 2 (z = 2.5),
  // base grain 3 at z = 0.5 (bin 0) and a flowing grain 4 in bin 0 (z = 0.7).
  SnapFixture f;
  f.box = Box{10.0, 10.0};
  f.add(1, 1, 1.5, 0.5);
  f.add(2, 1, 1.5, 0.5);
  f.add(1, 2, 2.5, 0.5);
  f.add(5, 5, 0.5, 0.5, true);
  f.add(5, 6, 0.7, 0.5);
  f.contacts = {contact(0, 1, 1.5, true),    // point in bin 1, sliding
                contact(0, 2, 2.0, false),   // point on the edge: bin 2
                contact(1, 2, 1.9, true),    // bin 1, sliding
                contact(0, 3, 0.9, true),    // with the base: bin 0, sliding
                contact(4, 3, 0.6, false),   // with the base: bin 0
                contact(2, 4, 1.2, false)};  // bin 1
  const Profiles p = profiles_of(f, DepthBins::make(1.0, 0.0), true);
  // χ: bin 0 contacts {0-3 s, 4-3}: 1/2; bin 1 {0-1 s, 1-2 s, 2-4}: 2/3; bin 2 {0-2}: 0.
  EXPECT_DOUBLE_EQ(p.chi[0], 0.5);
  EXPECT_DOUBLE_EQ(p.chi[1], 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(p.chi[2], 0.0);
  // Z_c at grain centres: grain 0 has 3 contacts, 1 has 2, 2 has 3, 4 has 2 (base counts).
  EXPECT_DOUBLE_EQ(p.Zc[0], 2.0);            // grain 4
  EXPECT_DOUBLE_EQ(p.Zc[1], (3.0 + 2.0) / 2);  // grains 0 and 1
  EXPECT_DOUBLE_EQ(p.Zc[2], 3.0);            // grain 2
  EXPECT_DOUBLE_EQ(p.n_contacts[1], 3.0);
}

TEST(Profiles, ContactPointsBelowTheBinsCountInTheLowestBin) {
  SnapFixture f;
  f.box = Box{10.0, 10.0};
  f.add(1, 1, 0.4, 0.5);
  f.add(1, 1, -0.5, 0.5, true);
  f.contacts = {contact(0, 1, -3.0, true)};
  const Profiles p = profiles_of(f, DepthBins::make(0.5, 1.0), true);
  EXPECT_DOUBLE_EQ(p.chi[0], 1.0);
  EXPECT_DOUBLE_EQ(p.n_contacts[0], 1.0);
}

TEST(BlockErrors, JackknifeOfAMeanIsTheStandardErrorOfBlockMeans) {
  // One grain, one bin; block b holds samples with v_x = u_b. The jackknife error of the
  // mass-weighted mean over equal blocks is sd(u) / sqrt(M) (sample sd, M - 1).
  OneGrainOneBin g;
  BlockAccumulator acc(chan::count(0), 4);
  const std::vector<double> u = {1.0, 1.4, 0.7, 1.1, 1.3, 0.9, 1.2, 0.8};  // 8 blocks
  for (std::size_t b = 0; b < u.size(); ++b) acc.add(g.sample(u[b]), double(b), g.f.energy);
  ASSERT_EQ(acc.chunks().size(), 8u);
  const EstimatorContext c = context(g.f, g.so.bins);
  const Estimate e = jackknife(acc.chunks(), 0, [&](const ProfileSums& s) { return estimate_profiles(s, c).prof.vx; });
  double mean = 0, ss = 0;
  for (double v : u) mean += v / u.size();
  for (double v : u) ss += (v - mean) * (v - mean);
  EXPECT_NEAR(e.value[0], mean, 1e-15);
  EXPECT_NEAR(e.error[0], std::sqrt(ss / (u.size() - 1) / u.size()), 1e-14);
  // The ninth sample makes 2 × 4 chunks merge into 4 of length 2, then a new one.
  acc.add(g.sample(u.back()), 8.0, g.f.energy);
  EXPECT_EQ(acc.chunks().size(), 5u);
  EXPECT_EQ(acc.chunks()[0].sums.samples, 2);
  EXPECT_EQ(acc.samples(), 9);
  EXPECT_EQ(acc.first_chunk_from(2.0), 1u);
  EXPECT_EQ(acc.first_chunk_from(2.5), 2u);
}

TEST(BlockErrors, TrendAcrossBlocksFindsACreepAndNotAPlateau) {
  // One grain, one bin, one sample per block at t = b holding v_x = u_b. A line u = 1 + 0.01 t
  // plus alternating noise of ±0.002 has slope 0.01 found within its error, and the error is
  // the scatter's; a plateau with the same noise has a slope within two errors of zero.
  OneGrainOneBin g;
  const EstimatorContext c = context(g.f, g.so.bins);
  const auto vx = [&](const ProfileSums& s) { return estimate_profiles(s, c).prof.vx; };
  for (const double slope : {0.01, 0.0}) {
    BlockAccumulator acc(chan::count(0), 8);
    for (int b = 0; b < 8; ++b) acc.add(g.sample(1.0 + slope * b + (b % 2 ? 0.002 : -0.002)), double(b), g.f.energy);
    const ChunkTrend tr = chunk_trend(acc.chunks(), 0, vx);
    ASSERT_EQ(tr.slope.size(), 1u);
    EXPECT_GT(tr.error[0], 0.0);
    EXPECT_LT(tr.error[0], 0.001);
    EXPECT_NEAR(tr.slope[0], slope, 2 * tr.error[0]) << slope;
  }
  // Fewer than three blocks: no trend.
  BlockAccumulator two(chan::count(0), 8);
  for (int b = 0; b < 2; ++b) two.add(g.sample(1.0), double(b), g.f.energy);
  EXPECT_TRUE(std::isnan(chunk_trend(two.chunks(), 0, vx).slope[0]));
}

// An in-memory checkpoint archive.
struct MemArchive : Archive {
  std::map<std::string, std::vector<double>> m;
  void put(const std::string& n, const std::vector<double>& v) override { m[n] = v; }
  std::vector<double> get(const std::string& n) const override { return m.at(n); }
  bool has(const std::string& n) const override { return m.count(n) != 0; }
};

TEST(ProfileObserver, AveragesOnlyMeasuringSamplesAndSurvivesACheckpoint) {
  SnapFixture f = sheared_layers(3, 4, 1.0, 1.0);
  ProfileOptions o;
  o.sampler.bins = DepthBins::make(1.0, 0.0);
  o.sampler.n_hist = 4;
  o.est = context(f, o.sampler.bins, 4);
  o.blocks = 4;
  ProfileObserver whole(o, nullptr), first(o, nullptr);
  auto feed = [&](ProfileObserver& obs, int from, int to) {
    for (int t = from; t < to; ++t) {
      for (std::size_t g = 0; g < f.g.size(); ++g) f.g.v[g].x() = (1.0 + 0.1 * t) * f.g.x[g].z();
      obs.observe(f.snap(false, t, /*measuring=*/t >= 3));
    }
  };
  feed(whole, 0, 20);
  feed(first, 0, 11);
  MemArchive ar;
  first.save(ar);
  ProfileObserver resumed(o, nullptr);
  resumed.load(ar);
  feed(resumed, 11, 20);
  const ProfileReport a = whole.report(), b = resumed.report();
  ASSERT_TRUE(a.has_data);
  EXPECT_EQ(a.samples, 17);  // t = 3 .. 19
  EXPECT_EQ(b.samples, 17);
  EXPECT_EQ(a.t_start, 3.0);
  const auto va = flatten(a.value), vb = flatten(b.value);
  ASSERT_EQ(va.size(), vb.size());
  for (std::size_t q = 0; q < va.size(); ++q) {
    if (std::isfinite(va[q]) || std::isfinite(vb[q])) {
      EXPECT_EQ(va[q], vb[q]) << q;
    }
  }
  // Mean factor over t = 3..19 is 1 + 0.1 × 11 = 2.1.
  EXPECT_NEAR(a.value.prof.vx[1], 2.1 * 1.5, 1e-12);
  const auto ea = flatten(a.error), eb = flatten(b.error);
  ASSERT_EQ(ea.size(), eb.size());
  for (std::size_t q = 0; q < ea.size(); ++q) {
    if (std::isfinite(ea[q]) || std::isfinite(eb[q])) {
      EXPECT_EQ(ea[q], eb[q]) << q;
    }
  }
}

TEST(ProfileObserver, ConvergesOnceEnoughBlocksHaveSmallErrors) {
  SnapFixture f = sheared_layers(3, 4, 1.0, 1.0);
  ProfileOptions o;
  o.sampler.bins = DepthBins::make(1.0, 0.0);
  o.sampler.n_hist = 0;
  o.est = context(f, o.sampler.bins);
  o.blocks = 4;
  o.block_samples = 3;  // blocks of at least three samples
  o.converge_tol = 0.05;
  f.contacts = {contact(0, 16, 1.0, true), contact(16, 32, 2.0, false)};  // χ, Z_c defined
  // Feeds 40 noisy samples; returns the first t at which obs says converged (-1: never).
  auto feed = [&](ProfileObserver& obs) {
    std::mt19937_64 rng(1);
    std::normal_distribution<double> N(0.0, 1.0);
    int first = -1;
    for (int t = 0; t < 40; ++t) {
      for (std::size_t g = 0; g < f.g.size(); ++g)
        f.g.v[g] = Vec3(f.g.x[g].z() * (1 + 0.02 * N(rng)), 0.1 * N(rng), 0.1 * N(rng));
      obs.observe(f.snap(true, t));
      if (first < 0 && obs.converged()) first = t;
    }
    return first;
  };
  ProfileObserver obs(o, nullptr);
  const int first = feed(obs);
  // Never before 4 blocks (the fourth starts at t = 9, blocks of 3 samples); T, the noisiest
  // average (2 % error after 40 samples), passes 5 % soon after.
  EXPECT_GE(first, 9);
  EXPECT_LE(first, 20);
  for (double tol : {0.0, 1e-3}) {
    o.converge_tol = tol;
    ProfileObserver never(o, nullptr);
    EXPECT_EQ(feed(never), -1) << tol;
  }
}

// A flow that accelerates early and is steady late: the halves test finds its steady onset late. A
// fixed-window measurement (no converge_tol) averages from that onset; an adaptive one
// (converge_tol > 0) reports the whole window its stopping rule judged, not its last blocks.
TEST(ProfileObserver, AdaptiveMeasurementAveragesTheWholeWindow) {
  SnapFixture f = sheared_layers(3, 4, 1.0, 1.0);
  ProfileOptions o;
  o.sampler.bins = DepthBins::make(1.0, 0.0);
  o.est = context(f, o.sampler.bins);
  o.blocks = 4;
  o.block_samples = 2;
  TimeSeriesOptions so;
  so.regime.window = 8.0;  // 40 samples: windows of 8, onset on a grid of 1
  auto report = [&](double converge_tol) {
    o.converge_tol = converge_tol;
    TimeSeriesObserver series(so);
    ProfileObserver obs(o, &series);
    for (int t = 0; t < 40; ++t) {
      const double factor = t < 24 ? 1.0 + 0.05 * t : 2.2;  // a ramp until t = 24, then flat
      for (std::size_t g = 0; g < f.g.size(); ++g) f.g.v[g].x() = factor * f.g.x[g].z();
      const Snapshot s = f.snap(false, t);
      series.observe(s);
      obs.observe(s);
    }
    EXPECT_EQ(series.final_verdict().regime, Regime::Steady);
    return obs.report();
  };
  const ProfileReport fixed = report(0.0), adaptive = report(0.02);
  EXPECT_TRUE(fixed.from_steady_onset);
  EXPECT_GE(fixed.t_start, 20.0);
  EXPECT_FALSE(adaptive.from_steady_onset);
  EXPECT_EQ(adaptive.t_start, 0.0);
  EXPECT_EQ(adaptive.samples, 40);
  // The whole window's mean factor: (24 × 1.575 + 16 × 2.2) / 40 = 1.825; V_x of the middle
  // bin (z = 1.5) is that times 1.5.
  EXPECT_NEAR(adaptive.value.prof.vx[1], 1.825 * 1.5, 1e-12);
}

// The trend test over the whole measuring stage (summary "trend_measured"): a noisy plateau
// whose noise hides its trend over the relaxation's 150 τ window is steady over 800 τ; a flow
// still approaching its plateau with a 150 τ time constant is not, however long the window.
TEST(TimeSeriesObserver, TrendOverTheMeasuringStage) {
  SnapFixture f = sheared_layers(3, 4, 1.0, 1.0);
  auto run = [&](auto factor_at, double measured_block = 0.0) {
    TimeSeriesOptions so;
    so.measured_block = measured_block;
    TimeSeriesObserver obs(so);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> N(0.0, 1.0);
    for (int k = 0; k <= 2200; ++k) {  // every 0.5 τ: 300 τ of relaxation, then 800 τ measured
      const double t = 0.5 * k;
      const double factor = factor_at(t, N(rng));  // one per sample: the whole layer's noise
      for (std::size_t g = 0; g < f.g.size(); ++g) f.g.v[g] = Vec3(factor * f.g.x[g].z(), 0, 0);
      const Snapshot s = f.snap(false, t, /*measuring=*/t >= 300.0);
      if (k == 0 || t == 300.0) obs.stage_begin(s);
      obs.observe(s);
    }
    return obs;
  };
  // One shared factor per sample, 8 % noise: block means of 10 τ vary by ~1.8 %.
  const TimeSeriesObserver plateau = run([](double, double n) { return 1.0 + 0.08 * n; });
  EXPECT_EQ(plateau.trend_now(1100.0, false).trend, Trend::Undecided);  // 150 τ: noise too large
  const nlohmann::json m = plateau.trend_over_last_stage(1100.0);
  EXPECT_TRUE(m["steady"].get<bool>()) << m.dump();
  EXPECT_NEAR(m["vx"]["window"].get<double>(), 800.0, 1.0);
  EXPECT_LT(m["vx"]["drift_bound"].get<double>(), 0.01);
  EXPECT_EQ(m["vx"]["blocks"].get<int>(), 80);  // the trend test's 10 τ blocks
  // With blocks as long as the profiles' error blocks (measured_block): 8 of 100 τ, still steady.
  const nlohmann::json m100 = run([](double, double n) { return 1.0 + 0.08 * n; }, 100.0).trend_over_last_stage(1100.0);
  EXPECT_EQ(m100["vx"]["blocks"].get<int>(), 8);
  EXPECT_TRUE(m100["steady"].get<bool>()) << m100.dump();
  const TimeSeriesObserver approach =
      run([](double t, double n) { return 1.0 - 0.3 * std::exp(-std::max(0.0, t - 300.0) / 150.0) + 0.08 * n; });
  const nlohmann::json a = approach.trend_over_last_stage(1100.0);
  EXPECT_FALSE(a["steady"].get<bool>()) << a.dump();
  EXPECT_EQ(a["vx"]["trend"].get<std::string>(), "rising");
}

TEST(ProfileObserver, ConvergedEndWithoutToleranceIsASceneError) {
  const std::string dir = testing::temp_dir("converge-check");
  const std::string scene = testing::write_scene(dir, "c", testing::tiny_chute(3.0, R"(
[[stage]]
name = "m"
duration = 10.0
measure = true
until = "converged"
)"));
  EXPECT_EQ(testing::run_chutelab("check " + scene), 2);
  EXPECT_EQ(testing::run_chutelab("check " + scene + " --set profiles.converge_tol=0.02"), 0);
}

TEST(ProfileObserver, CheckpointOfAnotherLayoutIsRefused) {
  ProfileOptions o;
  o.sampler.n_hist = 4;
  ProfileObserver a(o, nullptr);
  MemArchive ar;
  a.save(ar);
  o.sampler.n_hist = 5;
  ProfileObserver b(o, nullptr);
  EXPECT_THROW(b.load(ar), std::runtime_error);
}

}  // namespace
}  // namespace chute
