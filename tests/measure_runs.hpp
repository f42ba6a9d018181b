#pragma once
// The two real runs the stress and dissipation tests share (each run once per build, see
// cached_run): a static pile at θ = 15° and a steady flow at θ = 28°, both on the tiny soft
// chute (6 × 6 d, k_n = k0/1000, dt = t_c/25; one to two seconds of one core each).
#include "measure_fixtures.hpp"

namespace chute::testing {

inline std::string static_pile_run() {
  return cached_run("static-pile", tiny_chute(4.0, R"(
[regime]
window = 20.0
[[stage]]
name = "settle"
theta_deg = 15.0
duration = 200.0
until = "arrested"
[[stage]]
name = "measure"
theta_deg = 15.0
duration = 10.0
measure = true
)"));
}

inline std::string steady_flow_run() {
  // 216 grains fluctuate: V_x over 10-unit half-windows wanders by ±5 % and one such pair
  // of halves differed by 11 % on an AVX2 machine (a different rounding, so a different
  // trajectory), so the steady test is widened to 10 % over halves of 15 units (the
  // paper-sized defaults are 2 % over 100 units). Measured over seeds 1-7 with this window:
  // |drift| 1.2-3.8 %, every run steady. The first 40 units let the flow leave its start-up
  // acceleration behind before the judge may call it steady.
  return cached_run("steady-flow", tiny_chute(6.0, R"(
[regime]
window = 30.0
drift_tol = 0.1
ke_drift_tol = 0.2
[[stage]]
name = "start"
theta_deg = 28.0
duration = 40.0
[[stage]]
name = "relax"
theta_deg = 28.0
duration = 100.0
until = "steady"
[[stage]]
name = "measure"
theta_deg = 28.0
duration = 60.0
measure = true
)"));
}

// Grain density of the tiny chute's grains (diameters uniform in [0.9, 1.1], mean mass 1).
inline double tiny_rho() { return 6.0 / M_PI / ((std::pow(1.1, 4) - std::pow(0.9, 4)) / (4 * 0.2)); }

}  // namespace chute::testing
