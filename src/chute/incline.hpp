#pragma once
// The chute's frame: gravity of magnitude 1 tilted by θ about y, so the flow runs along +x and
// z stands up from the base. The engine knows only the vector; the chute's stages set it.
#include <cmath>

#include "engine/engine.hpp"

namespace chute {

inline Vec3 incline_gravity(double theta_deg) {
  const double t = theta_deg * M_PI / 180.0;
  return Vec3(std::sin(t), 0.0, -std::cos(t));
}

// Tilts the chute to θ: the next half kick already uses the new gravity.
inline void tilt(Engine& e, double theta_deg) { e.set_gravity(incline_gravity(theta_deg)); }

}  // namespace chute
