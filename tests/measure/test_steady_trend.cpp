// The adaptive stopping rules of measure/steady_trend.hpp on synthetic series: an exponential
// approach to a plateau with noise is not called steady before about three time constants (and
// only once it is within the tolerance of its plateau), a plateau is steady as soon as the window
// is full, slow growth is rising; arrest for good against a pause; sustained flow.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "measure/steady_trend.hpp"

using namespace chute;

namespace {

constexpr double kDt = 0.5;  // the time series interval of a run

struct Series {
  std::vector<double> t, y;
};

// y(t) = plateau (1 - a e^{-t/tau}) + white noise of relative size sigma, sampled every kDt.
Series approach(double t_end, double a, double tau, double sigma, unsigned seed, double plateau = 6.8) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma * plateau);
  Series s;
  for (double t = 0; t <= t_end + 1e-9; t += kDt) {
    s.t.push_back(t);
    s.y.push_back(plateau * (1.0 - a * std::exp(-t / tau)) + noise(rng));
  }
  return s;
}

// The first time (checked every kDt from the window's end on) at which the test says steady;
// `growing`: the test whose window grows up to p.max_window, the stage starting at t = 0.
double first_steady(const Series& s, const TrendParams& p, bool growing = false) {
  for (std::size_t r = 0; r < s.t.size(); ++r) {
    if (s.t[r] < p.window) continue;
    const TrendVerdict v = growing ? trend_test_growing(s.t, s.y, 0.0, s.t[r], p, 1e-3) : trend_test(s.t, s.y, s.t[r], p, 1e-3);
    if (v.trend == Trend::Steady) return s.t[r];
  }
  return NAN;
}

}  // namespace

TEST(SteadyTrend, ExponentialApproachIsNotSteadyBeforeThreeTimeConstants) {
  const TrendParams p;  // window 150, horizon 150, tol 1 %
  const double tau = 150.0;
  for (double a : {0.3, -0.3, 0.1}) {  // from below, from above (after the erase), a small step
    for (unsigned seed = 1; seed <= 5; ++seed) {
      const Series s = approach(2000, a, tau, 0.01, seed);
      const double t = first_steady(s, p);
      ASSERT_TRUE(std::isfinite(t)) << "a = " << a << ", seed " << seed;
      // Never before 3 time constants for the large steps; for the small step (10 %) never
      // before the remaining distance e^{-t/τ}·|a| is below the tolerance.
      if (std::fabs(a) >= 0.3) {
        EXPECT_GE(t, 3.0 * tau) << "a = " << a << ", seed " << seed;
      }
      EXPECT_LE(std::fabs(a) * std::exp(-t / tau), p.tol) << "a = " << a << ", seed " << seed << ", t = " << t;
      // ... and it does stop, within about 5 time constants.
      EXPECT_LE(t, 5.0 * tau) << "a = " << a;
    }
  }
}

TEST(SteadyTrend, TheOldHalvesTestWouldHavePassedTooEarly) {
  // The issue's case: with τ = 150 the means of the halves of the last 100 τ differ by
  // a (τ/50)(1 - e^{-1/3})² e^{-(t-100)/τ}; that falls below 2 % at t_h = 100 + τ ln(...), when
  // the flow is still more than 4 % from its plateau. The trend test at that time must not pass.
  const double tau = 150.0, a = 0.3;
  const double g = 1.0 - std::exp(-50.0 / tau);
  const double t_halves = 100.0 + tau * std::log(a * (tau / 50.0) * g * g / 0.02);
  const Series s = approach(t_halves, a, tau, 0.0, 1);
  EXPECT_GT(a * std::exp(-t_halves / tau), 0.04);  // still > 4 % away
  EXPECT_NE(trend_test(s.t, s.y, t_halves, TrendParams{}, 1e-3).trend, Trend::Steady);
}

TEST(SteadyTrend, PlateauIsSteadyOnceTheWindowIsFull) {
  const TrendParams p;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Series s = approach(400, 0.0, 150, 0.01, seed);
    EXPECT_EQ(first_steady(s, p), p.window) << "seed " << seed;
    // A window not yet filled is never steady.
    EXPECT_EQ(trend_test(s.t, s.y, 100, p, 1e-3).trend, Trend::TooShort);
  }
}

TEST(SteadyTrend, NoiseTooLargeToBoundTheTrendIsUndecidedNotSteady) {
  const TrendParams p;
  const Series s = approach(400, 0.0, 150, 0.2, 3);  // 20 % noise: the slope's error alone exceeds 1 %
  const TrendVerdict v = trend_test(s.t, s.y, 400, p, 1e-3);
  EXPECT_EQ(v.trend, Trend::Undecided) << v.reason;
}

TEST(SteadyTrend, SlowGrowthIsRising) {
  // 1 % per 100 time units (the μ = 0.2 flow of the reference runs keeps accelerating).
  Series s;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (double t = 0; t <= 1000; t += kDt) {
    s.t.push_back(t);
    s.y.push_back(10.0 * (1.0 + 1e-4 * t) * (1.0 + noise(rng)));
  }
  for (double t_to : {300.0, 600.0, 1000.0}) {
    const TrendVerdict v = trend_test(s.t, s.y, t_to, TrendParams{}, 1e-3);
    EXPECT_EQ(v.trend, Trend::Rising) << v.reason;
    EXPECT_NEAR(v.drift, 0.015 / (1.0 + 1e-4 * (t_to - 75)), 0.004);  // 150 × 1e-4 relative
  }
}

// The window that grows with the noise (trend_test_growing): noise that leaves a plateau
// undecided over 150 τ is steady over a longer window; an exponential approach is still not
// relaxed before three time constants, nor further than the tolerance from its plateau; a slow
// growth hidden by noise over 150 τ is never steady.
TEST(SteadyTrend, GrowingWindowDecidesANoisyPlateau) {
  TrendParams p;
  p.max_window = 1200;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Series s = approach(1200, 0.0, 150, 0.2, seed);  // 20 % noise
    EXPECT_EQ(trend_test(s.t, s.y, 1200, TrendParams{}, 1e-3).trend, Trend::Undecided) << "seed " << seed;
    const TrendVerdict v = trend_test_growing(s.t, s.y, 0.0, 1200, p, 1e-3);
    EXPECT_EQ(v.trend, Trend::Steady) << "seed " << seed << ": " << v.reason;
    EXPECT_GE(v.window, 600.0);
    // Never reaching before the stage's start: from t = 500 on only 600 τ may be used.
    EXPECT_LE(trend_test_growing(s.t, s.y, 500.0, 1200, p, 1e-3).window, 600.0);
  }
  // max_window at or below window: the fixed test.
  const Series s = approach(1200, 0.0, 150, 0.2, 1);
  EXPECT_EQ(trend_test_growing(s.t, s.y, 0.0, 1200, TrendParams{}, 1e-3).trend, Trend::Undecided);
}

TEST(SteadyTrend, GrowingWindowStillWaitsForAnExponentialApproach) {
  TrendParams p;
  const double tau = 150.0;
  for (double max_window : {600.0, 1200.0}) {
    p.max_window = max_window;
    for (double sigma : {0.01, 0.05}) {
      for (double a : {0.3, -0.3}) {
        for (unsigned seed = 1; seed <= 5; ++seed) {
          const double t = first_steady(approach(2500, a, tau, sigma, seed), p, /*growing=*/true);
          const std::string at = "max " + std::to_string(max_window) + ", sigma " + std::to_string(sigma) +
                                 ", a = " + std::to_string(a) + ", seed " + std::to_string(seed);
          ASSERT_TRUE(std::isfinite(t)) << at;
          EXPECT_GE(t, 3.0 * tau) << at;
          EXPECT_LE(std::fabs(a) * std::exp(-t / tau), p.tol) << at << ", t = " << t;
        }
      }
    }
  }
}

TEST(SteadyTrend, GrowingWindowNeverPassesASlowGrowthUnderNoise) {
  Series s;  // 2 % per 100 τ under 10 % noise
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.1);
  for (double t = 0; t <= 1000; t += kDt) {
    s.t.push_back(t);
    s.y.push_back(10.0 * (1.0 + 2e-4 * t) * (1.0 + noise(rng)));
  }
  TrendParams p;
  p.max_window = 1000;
  EXPECT_EQ(trend_test(s.t, s.y, 1000, TrendParams{}, 1e-3).trend, Trend::Undecided);
  for (double t_to = 150; t_to <= 1000; t_to += 10) {
    const TrendVerdict v = trend_test_growing(s.t, s.y, 0.0, t_to, p, 1e-3);
    EXPECT_NE(v.trend, Trend::Steady) << "t = " << t_to << ": " << v.reason;
  }
  // The longest window shows the growth for what it is.
  TrendParams longest;
  longest.window = 600;
  EXPECT_EQ(trend_test(s.t, s.y, 1000, longest, 1e-3).trend, Trend::Rising);
}

TEST(SteadyTrend, ArrestForGoodButNotAPause) {
  const ArrestParams p;  // 1e-4, 2, 20
  Series decay, pause;
  for (double t = 0; t <= 60; t += kDt) {
    decay.t.push_back(t);
    decay.y.push_back(0.5 * std::exp(-t / 3.0));  // a pile stopping
    pause.t.push_back(t);
    // Stops, then restarts: below the threshold around t = 40, rising again after.
    pause.y.push_back(t < 40 ? 0.5 * std::exp(-t / 3.0) : 1e-6 * std::exp((t - 40) / 1.0));
  }
  EXPECT_FALSE(arrested_for_good(decay.t, decay.y, 15, p));  // the decay window is not filled yet
  EXPECT_FALSE(arrested_for_good(decay.t, decay.y, 22, p));  // KE still 3e-4 > 1e-4
  EXPECT_TRUE(arrested_for_good(decay.t, decay.y, 40, p));
  // At t = 45 the mean over the last 2 time units is still below 1e-4 (1e-6 e^{3..5}: ~7e-5),
  // but the energy is rising again: a pause, not an arrest.
  EXPECT_FALSE(arrested_for_good(pause.t, pause.y, 45, p));
}

TEST(SteadyTrend, SustainedFlowNeedsTimeAndNoFall) {
  const FlowParams p;  // min 100, flow_ke 1e-2, trend over 50 at 5 %
  const Series steady = approach(300, 0.0, 150, 0.02, 5, 0.5);  // KE 0.5 per grain
  EXPECT_FALSE(flow_sustained(steady.t, steady.y, 0, 80, p));   // too early
  EXPECT_TRUE(flow_sustained(steady.t, steady.y, 0, 200, p));
  Series dying;
  for (double t = 0; t <= 300; t += kDt) {
    dying.t.push_back(t);
    dying.y.push_back(0.5 * std::exp(-t / 100.0));  // a flow slowly stopping
  }
  EXPECT_FALSE(flow_sustained(dying.t, dying.y, 0, 200, p));
}

// ---- on short real runs (the tiny soft chute of the measurement tests) ----
#include "measure_fixtures.hpp"

namespace {
std::string adaptive_protocol(double theta, const std::string& relax_until = "relaxed") {
  std::ostringstream o;
  o << R"([profiles]
converge_tol = 0.2
block_time = 1.0
[regime]
trend_window = 20.0
trend_block = 2.0
trend_horizon = 20.0
trend_tol = 0.1
arrest_decay_window = 10.0
flow_window = 30.0
flow_tol = 0.2
[[stage]]
name = "erase"
theta_deg = 40.0
duration = 5.0
[[stage]]
name = "relax"
theta_deg = )" << theta << R"(
duration = 300.0
min_duration = 30.0
until = ")" << relax_until << R"("
[[stage]]
name = "measure"
theta_deg = )" << theta << R"(
duration = 100.0
min_duration = 10.0
measure = true
until = "measured"
)";
  return o.str();
}
}  // namespace

TEST(AdaptiveRun, AFlowRelaxesThenMeasuresToTheTolerance) {
  const std::string dir = chute::testing::cached_run("adaptive-flow", chute::testing::tiny_chute(6.0, adaptive_protocol(26.0)));
  ASSERT_FALSE(dir.empty());
  const auto s = chute::testing::read_json(dir + "/summary.json");
  const auto& relax = s["stopping"]["relax"];
  const auto& measure = s["stopping"]["measure"];
  EXPECT_EQ(relax["ended_by"], "relaxed") << s["stopping"].dump();
  EXPECT_GE(relax["time"].get<double>(), 30.0 - 1e-9);  // not before min_duration ...
  EXPECT_LT(relax["time"].get<double>(), 300.0);        // ... and well before the longest
  EXPECT_EQ(relax["max"], 300.0);
  EXPECT_EQ(measure["ended_by"], "converged") << s["stopping"].dump();
  EXPECT_GE(measure["time"].get<double>(), 10.0 - 1e-9);
  EXPECT_LE(measure["time"].get<double>(), 100.0);
  // The times add up to the run's clock (erase 5 + relax + measure, to whole steps).
  EXPECT_NEAR(5.0 + relax["time"].get<double>() + measure["time"].get<double>(), s["time"].get<double>(), 0.01);
  // Converged: every depth average's relative error at the tolerance (over the whole measuring
  // window, which is what the summary reports unless it averaged from a steady onset).
  if (!s["averaging_window"]["from_steady_onset"].get<bool>()) {
    for (const char* k : {"phi", "vx", "T", "Zc", "chi"})
      EXPECT_LE(s["averages_err"][k].get<double>() / std::fabs(s["averages"][k].get<double>()), 0.2 + 1e-9) << k;
  }
}

TEST(AdaptiveRun, APileBelowThresholdEndsAsArrested) {
  const std::string dir = chute::testing::cached_run("adaptive-pile", chute::testing::tiny_chute(4.0, adaptive_protocol(15.0)));
  ASSERT_FALSE(dir.empty());
  const auto s = chute::testing::read_json(dir + "/summary.json");
  EXPECT_EQ(s["stopping"]["relax"]["ended_by"], "arrested") << s["stopping"].dump();
  EXPECT_EQ(s["stopping"]["measure"]["ended_by"], "arrested") << s["stopping"].dump();
  // Arrest is judged from min_duration on, and a decay window later at the earliest.
  EXPECT_GE(s["stopping"]["relax"]["time"].get<double>(), 30.0 - 1e-9);
  EXPECT_LT(s["stopping"]["relax"]["time"].get<double>(), 100.0);
}

TEST(AdaptiveRun, DecidedEndsAtArrestOrASustainedFlow) {
  const std::string pile = chute::testing::cached_run("decided-pile", chute::testing::tiny_chute(4.0, adaptive_protocol(15.0, "decided")));
  const std::string flow = chute::testing::cached_run("decided-flow", chute::testing::tiny_chute(6.0, adaptive_protocol(26.0, "decided")));
  ASSERT_FALSE(pile.empty());
  ASSERT_FALSE(flow.empty());
  const auto p = chute::testing::read_json(pile + "/summary.json"), f = chute::testing::read_json(flow + "/summary.json");
  EXPECT_EQ(p["stopping"]["relax"]["ended_by"], "arrested") << p["stopping"].dump();
  EXPECT_EQ(f["stopping"]["relax"]["ended_by"], "flowing") << f["stopping"].dump();
  // A sustained flow needs a full flow window in the stage; an arrest a decay window.
  EXPECT_GE(f["stopping"]["relax"]["time"].get<double>(), 30.0 - 1e-9);
  EXPECT_LT(f["stopping"]["relax"]["time"].get<double>(), 300.0);
  EXPECT_GT(f["final_kinetic_energy"].get<double>() / f["N_flowing"].get<double>(), 1e-3);
}
