#include "run/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace chute {

bool Progress::stdout_is_terminal() { return isatty(fileno(stdout)) != 0; }

Progress::Progress(double line_interval_s, bool quiet)
    : interval_(line_interval_s), quiet_(quiet), tty_(stdout_is_terminal()),
      start_(clock::now()), last_(start_) {}

static std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = static_cast<long>(s + 0.5);
  char b[32];
  if (t >= 3600) std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else std::snprintf(b, sizeof b, "%02ld:%02ld", t / 60, t % 60);
  return b;
}

void Progress::update(const std::string& stage, double t, double t_end, double pss, bool force) {
  if (quiet_) return;
  const auto now = clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  const double wall = std::chrono::duration<double>(now - start_).count();
  if (!force && since < (tty_ ? 0.25 : interval_)) return;
  last_ = now;
  const double frac = t_end > 0 ? std::min(1.0, t / t_end) : 1.0;
  const double eta = frac > 0 ? wall * (1 - frac) / frac : NAN;
  if (tty_) {
    const int w = 28, fill = static_cast<int>(frac * w);
    std::string bar(fill, '#');
    bar += std::string(w - fill, '.');
    std::printf("\r[%s] %5.1f%%  %-8s t=%9.2f  ETA %s  %.2fM p-steps/s   ", bar.c_str(),
                100 * frac, stage.c_str(), t, hms(eta).c_str(), pss / 1e6);
    drawn_ = true;
  } else {
    std::printf("progress %5.1f%%  stage %s  t = %.2f / %.2f  elapsed %s  ETA %s  %.2fM particle-steps/s\n",
                100 * frac, stage.c_str(), t, t_end, hms(wall).c_str(), hms(eta).c_str(), pss / 1e6);
  }
  std::fflush(stdout);
}

void Progress::done() {
  if (drawn_) std::printf("\n");
  drawn_ = false;
  std::fflush(stdout);
}

}  // namespace chute
