#include "measure/slab_volume.hpp"

#include <algorithm>

namespace chute {

double sphere_volume_below(double zc, double r, double z) {
  const double h = std::clamp(z - (zc - r), 0.0, 2.0 * r);
  // The upper cap is computed from its complement so that a sphere cut at its centre gives
  // exactly half the volume on each side in floating point.
  if (h > r) {
    const double k = 2.0 * r - h;
    return sphere_volume(r) - M_PI * k * k * (3.0 * r - k) / 3.0;
  }
  return M_PI * h * h * (3.0 * r - h) / 3.0;
}

}  // namespace chute
