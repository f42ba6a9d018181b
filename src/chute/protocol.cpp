#include "chute/protocol.hpp"

#include <stdexcept>

namespace chute {

std::vector<Stage> default_protocol(double erase_theta, double erase_duration, double theta,
                                    double relax_duration, double measure_duration) {
  std::vector<Stage> s;
  if (erase_duration > 0) s.push_back({"erase", erase_theta, erase_duration, false, StageEnd::Duration});
  if (relax_duration > 0) s.push_back({"relax", theta, relax_duration, false, StageEnd::Duration});
  if (measure_duration > 0) s.push_back({"measure", theta, measure_duration, true, StageEnd::Duration});
  return s;
}

StageEnd stage_end_from_string(const std::string& s) {
  if (s == "duration") return StageEnd::Duration;
  if (s == "arrested") return StageEnd::Arrested;
  if (s == "steady") return StageEnd::Steady;
  if (s == "converged") return StageEnd::Converged;
  if (s == "relaxed") return StageEnd::Relaxed;
  if (s == "measured") return StageEnd::Measured;
  if (s == "decided") return StageEnd::Decided;
  throw std::invalid_argument("unknown stage end condition '" + s + "'");
}

const char* to_string(StageEnd e) {
  switch (e) {
    case StageEnd::Duration: return "duration";
    case StageEnd::Arrested: return "arrested";
    case StageEnd::Steady: return "steady";
    case StageEnd::Converged: return "converged";
    case StageEnd::Relaxed: return "relaxed";
    case StageEnd::Measured: return "measured";
    case StageEnd::Decided: return "decided";
  }
  return "?";
}

}  // namespace chute
