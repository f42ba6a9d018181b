#pragma once
// The flow regime from the kinetic-energy and mean-velocity series (scene keys [regime]):
//   arrested      the mean kinetic energy per flowing grain over the last arrest_time is
//                 below ke_arrest (no sustained flow);
//   accelerating  the mean velocity of the second half of the window exceeds that of the
//                 first half by more than drift_tol (relative), the kinetic energy growing too;
//   steady        |relative change of V_x between the halves| <= drift_tol and that of the
//                 kinetic energy <= ke_drift_tol;
//   transient     anything else: decelerating (towards arrest or towards a slower steady
//                 flow: a decay is not called arrest before the energy is actually gone), or
//                 too few samples.
// The window is the last `window` time units of the interval examined (all of it if shorter).
// In a steady run the steady onset is the earliest time (on a grid of onset_step × window)
// from which every window of that length passes the steady test.
#include <string>
#include <vector>

namespace chute {

enum class Regime { Arrested, Steady, Accelerating, Transient };
const char* to_string(Regime r);

struct RegimeParams {
  double window = 100.0;      // sqrt(d/g)
  double drift_tol = 0.02;    // relative change of V_x between the window's halves
  double ke_drift_tol = 0.06; // same for the kinetic energy (∝ V²)
  double ke_arrest = 1e-4;    // m g d per flowing grain
  double arrest_time = 2.0;   // sqrt(d/g) over which the mean KE must be below ke_arrest
  double onset_step = 0.125;  // steady-onset search step, as a fraction of the window
};

struct RegimeVerdict {
  Regime regime = Regime::Transient;
  double t_from = 0, t_to = 0;  // interval examined
  double window = 0;            // length of the trailing window used
  double drift_vx = 0, drift_ke = 0;
  double vx_mean = 0, ke_mean = 0;  // over the window
  double steady_onset = 0;      // steady runs: start of the steady part (NaN otherwise)
  int samples = 0;
  std::string reason;
};

// t must be increasing; rows with t_from <= t <= t_to are examined.
RegimeVerdict classify_regime(const std::vector<double>& t, const std::vector<double>& ke,
                              const std::vector<double>& vx, double t_from, double t_to,
                              const RegimeParams& p);

// Relative change between the means of the second and first halves of [a, b] (by time).
struct Drift {
  double vx = 0, ke = 0, vx_mean = 0, ke_mean = 0;
  double ke_first = 0, ke_second = 0;  // means over the two halves
  int samples = 0;
};
Drift halves_drift(const std::vector<double>& t, const std::vector<double>& ke,
                   const std::vector<double>& vx, double a, double b, double v_floor);

}  // namespace chute
