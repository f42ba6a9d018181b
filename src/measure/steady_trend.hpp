#pragma once
// Adaptive stopping rules, as pure functions of a time series (docs/measurements.md,
// "Adaptive stopping").
//
// Relaxation: a flow relaxing towards its plateau as y∞ + b e^{-t/τ} has, at time t, a remaining
// distance to the plateau of τ·|dy/dt|. The trend test fits a straight line to block means over
// a long trailing window and bounds that distance from above: steady only when
//     (|slope| + z·σ_slope) · horizon  <=  tol · |mean|
// with horizon the longest relaxation time the flow is assumed to have (150 sqrt(d/g) measured
// for this setup). The upper bound (+ z σ) is what keeps noise from passing a relaxing flow:
// a window too short or too noisy to show that the trend is small is not steady. The fitted
// slope over a window of length W on an exponential approach is (e^{W/τ} − 1) τ/W times the
// slope at its end, so the test errs on the late side.
#include <string>
#include <vector>

namespace chute {

struct TrendParams {
  double window = 150.0;   // trailing window, sqrt(d/g)
  double block = 10.0;     // block length for the block means (longer than the correlation time)
  double horizon = 150.0;  // assumed longest relaxation time, sqrt(d/g)
  double tol = 0.01;       // relative distance to the plateau accepted
  double z = 2.0;          // standard errors added to |slope|
  double max_window = 0;   // trend_test_growing: the longest window tried (<= window: `window` only)
};

enum class Trend { Steady, Rising, Falling, Undecided, TooShort };
const char* to_string(Trend t);

struct TrendVerdict {
  Trend trend = Trend::TooShort;
  double mean = 0;         // mean over the window
  double slope = 0;        // per sqrt(d/g), least squares through the block means
  double slope_err = 0;    // its standard error (from the residuals of the block means)
  double drift = 0;        // slope · horizon / |mean|: the estimated relative distance to the plateau
  double drift_bound = 0;  // (|slope| + z σ) · horizon / |mean|
  int blocks = 0;
  double window = 0;       // the trailing window the verdict is over
  std::string reason;
};

// Rows with t_to − window <= t <= t_to; t increasing. floor: |mean| below this is replaced by it
// (a flow near rest is not divided by its own tiny speed).
TrendVerdict trend_test(const std::vector<double>& t, const std::vector<double>& y, double t_to,
                        const TrendParams& p, double floor);

// The trend test over a window that grows with the noise: when the trailing window p.window
// is not steady, windows of 2, 4, ... times it are tried, up to p.max_window and never reaching
// before t_from (the stage's start); the first that is steady is the verdict, else the verdict
// of p.window (what the flow does now). A longer window is conservative on an approach to a
// plateau (the line through more of an exponential approach is steeper than its end), so it
// passes where the short one did not only when the short one's error was too large to bound
// the trend (noise), not when the flow still relaxes.
TrendVerdict trend_test_growing(const std::vector<double>& t, const std::vector<double>& y, double t_from,
                                double t_to, const TrendParams& p, double floor);

// Arrest that is for good (θ_stop brackets): the kinetic energy per grain is below ke_arrest on
// average over the last arrest_time AND has not risen over the trailing decay_window: the mean of
// its last quarter is at most those of its first and third quarters. A pause (the energy drops,
// then the flow picks up again) shows as a rise and is not arrest.
struct ArrestParams {
  double ke_arrest = 1e-4;     // m g d per flowing grain
  double arrest_time = 2.0;    // sqrt(d/g)
  double decay_window = 20.0;  // sqrt(d/g)
};
bool arrested_for_good(const std::vector<double>& t, const std::vector<double>& ke, double t_to,
                       const ArrestParams& p);

// Sustained flow (θ_stop brackets): the flow has run for at least min_time and its kinetic energy
// over the trailing window is neither falling towards arrest (trend test on KE not Falling) nor
// below flow_ke (ke_arrest × 100) on average.
struct FlowParams {
  double min_time = 100.0;  // sqrt(d/g) in the stage before a flow can be called sustained
  double flow_ke = 1e-2;    // mean KE per grain above this (an rms speed of 0.14 sqrt(gd))
  TrendParams trend{50.0, 5.0, 150.0, 0.05, 2.0};
};
bool flow_sustained(const std::vector<double>& t, const std::vector<double>& ke, double t_from, double t_to,
                    const FlowParams& p);

}  // namespace chute
