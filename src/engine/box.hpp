#pragma once
// The simulation box: periodic in x and y, open in z (the base closes it from below).
#include <cmath>

#include "model/vec.hpp"

namespace chute {

struct Box {
  double lx = 25.3, ly = 20.0;

  // Wrap a coordinate into [0, L); returns the number of box lengths it moved.
  static int wrap(double& c, double l) {
    const double k = std::floor(c / l);
    c -= k * l;
    if (c >= l) c -= l;  // guard rounding at the upper edge
    return static_cast<int>(k);
  }
  // Minimum-image separation (valid while |d| < L/2, guaranteed by the cutoff check).
  Vec3 min_image(Vec3 d) const {
    d.x() -= lx * std::nearbyint(d.x() / lx);
    d.y() -= ly * std::nearbyint(d.y() / ly);
    return d;
  }
};

}  // namespace chute
