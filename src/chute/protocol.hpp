#pragma once
// The protocol: an ordered list of stages, each at one inclination, with a duration and an
// optional early end condition.
#include <string>
#include <vector>

namespace chute {

// Relaxed: steady by the trend test (measure/steady_trend.hpp), or arrested.
// Measured: every depth average converged (profiles.converge_tol), or arrested.
// Decided: arrested for good, or a sustained flow (θ_stop brackets).
enum class StageEnd { Duration, Arrested, Steady, Converged, Relaxed, Measured, Decided };

struct Stage {
  std::string name;
  double theta_deg = 0.0;
  double duration = 0.0;  // sqrt(d/g); the longest, when an end condition is set
  bool measure = false;   // observers that average do so only in measuring stages
  StageEnd until = StageEnd::Duration;
  double min_duration = 0.0;  // sqrt(d/g): no end condition is judged before this
};

// The paper's protocol: tilt to about 40° to erase the initial state, relax at θ, measure at θ.
std::vector<Stage> default_protocol(double erase_theta, double erase_duration, double theta,
                                    double relax_duration, double measure_duration);

StageEnd stage_end_from_string(const std::string& s);
const char* to_string(StageEnd e);

}  // namespace chute
