#pragma once
// The protocol: an ordered list of stages, each at one inclination, with a duration and an
// optional early end condition.
#include <string>
#include <vector>

namespace chute {

enum class StageEnd { Duration, Arrested, Steady, Converged };

struct Stage {
  std::string name;
  double theta_deg = 0.0;
  double duration = 0.0;  // sqrt(d/g); the longest, when an end condition is set
  bool measure = false;   // observers that average do so only in measuring stages
  StageEnd until = StageEnd::Duration;
};

// The paper's protocol: tilt to about 40° to erase the initial state, relax at θ, measure at θ.
std::vector<Stage> default_protocol(double erase_theta, double erase_duration, double theta,
                                    double relax_duration, double measure_duration);

StageEnd stage_end_from_string(const std::string& s);
const char* to_string(StageEnd e);

}  // namespace chute
