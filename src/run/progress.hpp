#pragma once
// Progress of a long run: a redrawn bar on a terminal, plain periodic lines otherwise.
#include <chrono>
#include <cstdint>
#include <string>

namespace chute {

class Progress {
 public:
  Progress(double line_interval_s, bool quiet);
  // stage: name; t, t_end: simulated time now and at the end of the run; pss: particle-steps/s
  void update(const std::string& stage, double t, double t_end, double pss, bool force = false);
  void done();
  static bool stdout_is_terminal();

 private:
  using clock = std::chrono::steady_clock;
  double interval_;
  bool quiet_, tty_;
  clock::time_point start_, last_;
  bool drawn_ = false;
};

}  // namespace chute
