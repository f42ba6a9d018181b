// The flow-regime classifier on synthetic series with known behaviour, and on two short real
// runs well below and well above the flow threshold (the first also ends its stage by the
// "arrested" judge).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <map>

#include "measure/regime.hpp"
#include "measure/timeseries_observer.hpp"
#include "measure_runs.hpp"

namespace chute {
namespace {

struct Series {
  std::vector<double> t, ke, vx;
};

template <class F>
Series make(double t1, double dt, F f) {
  Series s;
  for (double t = 0; t <= t1 + 1e-9; t += dt) {
    double ke, vx;
    f(t, ke, vx);
    s.t.push_back(t);
    s.ke.push_back(ke);
    s.vx.push_back(vx);
  }
  return s;
}

RegimeParams params(double window) {
  RegimeParams p;
  p.window = window;
  return p;
}

TEST(Regime, DecayBelowThresholdIsArrested) {
  const Series s = make(60, 0.5, [](double t, double& ke, double& vx) {
    vx = std::exp(-t / 4);
    ke = 0.5 * vx * vx + 1e-7;
  });
  const RegimeVerdict v = classify_regime(s.t, s.ke, s.vx, 0, 60, params(40));
  EXPECT_EQ(v.regime, Regime::Arrested) << v.reason;
  // Still decaying but above the threshold at t = 20: not yet arrested, not steady.
  const RegimeVerdict w = classify_regime(s.t, s.ke, s.vx, 0, 12, params(40));
  EXPECT_EQ(w.regime, Regime::Transient) << w.reason;
}

TEST(Regime, NoisyPlateauIsSteady) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> N(0.0, 1.0);
  const Series s = make(200, 0.5, [&](double, double& ke, double& vx) {
    vx = 2.0 * (1 + 0.01 * N(rng));
    ke = 0.5 * vx * vx + 0.3 * (1 + 0.02 * N(rng));
  });
  const RegimeVerdict v = classify_regime(s.t, s.ke, s.vx, 0, 200, params(100));
  EXPECT_EQ(v.regime, Regime::Steady) << v.reason;
  EXPECT_LT(std::fabs(v.drift_vx), 0.02);
  EXPECT_EQ(v.steady_onset, 0.0);  // steady from the start
  EXPECT_NEAR(v.vx_mean, 2.0, 0.01);
}

TEST(Regime, GrowthIsAccelerating) {
  const Series s = make(200, 0.5, [](double t, double& ke, double& vx) {
    vx = 1.0 + 0.005 * t;  // +25 % over the 100-unit window: halves differ by ~ 15 %
    ke = 0.5 * vx * vx;
  });
  const RegimeVerdict v = classify_regime(s.t, s.ke, s.vx, 0, 200, params(100));
  EXPECT_EQ(v.regime, Regime::Accelerating) << v.reason;
  EXPECT_GT(v.drift_vx, 0.1);
}

TEST(Regime, RelaxationBecomesSteadyAndTheOnsetComesAfterTheTransient) {
  // V relaxes from 3.5 to 2 with time constant 30. A 100-unit window starting at t0 has
  // halves differing by 0.9 (1 - e^{-5/3})² e^{-t0/30}: under 2 % of V ≈ 2 from t0 ≈ 81, so
  // the onset is the first grid point (steps of 12.5) past it: 87.5.
  const Series s = make(600, 0.5, [](double t, double& ke, double& vx) {
    vx = 2.0 + 1.5 * std::exp(-t / 30);
    ke = 0.5 * vx * vx;
  });
  const RegimeVerdict early = classify_regime(s.t, s.ke, s.vx, 0, 80, params(100));
  EXPECT_EQ(early.regime, Regime::Transient) << early.reason;
  EXPECT_LT(early.drift_vx, -0.02);
  const RegimeVerdict v = classify_regime(s.t, s.ke, s.vx, 0, 600, params(100));
  EXPECT_EQ(v.regime, Regime::Steady) << v.reason;
  EXPECT_DOUBLE_EQ(v.steady_onset, 87.5);
}

TEST(Regime, TooFewSamplesIsTransient) {
  const Series s = make(1, 0.5, [](double, double& ke, double& vx) { vx = 1; ke = 0.5; });
  EXPECT_EQ(classify_regime(s.t, s.ke, s.vx, 0, 1, params(100)).regime, Regime::Transient);
}

// ---- real runs (tiny soft chutes; each a second or two) ----

TEST(RegimeRuns, WellBelowTheThresholdArrestsAndEndsItsStage) {
  // The shared static pile (measure_runs.hpp): θ = 15°, a 200-unit stage until "arrested".
  const std::string run = testing::static_pile_run();
  ASSERT_FALSE(run.empty()) << "the shared static-pile run failed";
  const auto s = testing::read_json(run + "/summary.json");
  EXPECT_EQ(s["stages"][0]["ended_by"], "arrested");
  EXPECT_LT(s["time"].get<double>(), 100.0);  // the judge ended the 200-unit stage early
  EXPECT_EQ(s["regime"], "arrested");
  EXPECT_LT(s["regime_detail"]["ke_mean"].get<double>(), 1e-4);
}

TEST(RegimeRuns, WellAboveTheThresholdAccelerates) {
  const std::string dir = testing::temp_dir("regime-above");
  const std::string scene = testing::write_scene(dir, "above", testing::tiny_chute(4.0, R"(
[flow]
theta_deg = 36.0
[protocol]
erase_duration = 0.0
relax_duration = 5.0
measure_duration = 30.0
[regime]
window = 20.0
[profiles]
enabled = false
)"));
  ASSERT_EQ(testing::run_chutelab("run " + scene + " -o " + dir + "/run -q -j 1"), 0);
  const auto s = testing::read_json(dir + "/run/summary.json");
  EXPECT_EQ(s["regime"], "accelerating") << s["regime_detail"].dump();
  EXPECT_GT(s["regime_detail"]["drift_vx"].get<double>(), 0.05);
}

}  // namespace
}  // namespace chute

namespace chute {
namespace {

struct MemArchive : Archive {
  std::map<std::string, std::vector<double>> m;
  void put(const std::string& n, const std::vector<double>& v) override { m[n] = v; }
  std::vector<double> get(const std::string& n) const override { return m.at(n); }
  bool has(const std::string& n) const override { return m.count(n) != 0; }
};

TEST(TimeSeries, CsvColumnsAndCheckpointRoundTrip) {
  testing::SnapFixture f;
  f.box = Box{4.0, 4.0};
  f.add(1, 1, 0.5, 0.5, true);
  const auto a = f.add(1, 1, 1.4, 0.5);
  f.g.v[a] = Vec3(2.0, 0, 0);
  TimeSeriesOptions o;
  TimeSeriesObserver ts(o);
  Snapshot s0 = f.snap(false, 0.0, false);
  s0.stage = "erase, fast";  // a name that needs quoting in CSV
  ts.stage_begin(s0);
  ts.observe(s0);
  ContactRecord c{};
  c.n = c.ft = c.point = Vec3::Zero();  // Eigen's vectors start uninitialised even in ContactRecord{}
  f.contacts = {c};
  f.contacts[0].i = 1;
  f.contacts[0].j = 0;
  f.contacts[0].sliding = 1;
  Snapshot s1 = f.snap(true, 1.0, true);
  ts.stage_begin(s1);
  ts.observe(s1);
  const std::string csv = ts.series().csv();
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,stage,ke,vx_mean,theta,measuring,ke_rot,z_com,zc,chi,e_elastic,w_gravity,e_dissipated");
  EXPECT_NE(csv.find("\n0,\"erase, fast\",2,2,0,0,"), std::string::npos);
  EXPECT_NE(csv.find("\n1,measure,2,2,0,1,0,1.4,1,1,"), std::string::npos);  // ke = ½ m v² = 2
  MemArchive ar;
  ts.save(ar);
  TimeSeriesObserver back(o);
  back.load(ar);
  EXPECT_EQ(back.series().csv(), csv);
  // Resuming inside the "measure" stage keeps its start time (1.0), not the resume time.
  Snapshot s2 = f.snap(true, 5.0, true);
  back.stage_begin(s2);
  EXPECT_EQ(back.stage_verdict(5.0).t_from, 1.0);
}

}  // namespace
}  // namespace chute
