#pragma once
// Exact volume of a sphere inside a horizontal slab (sphere–plane caps), used for the volume
// fraction φ(z): each grain contributes the part of its volume that lies in each bin.
#include <cmath>

namespace chute {

// Volume of the sphere (centre height zc, radius r) lying below the plane z: a spherical cap
// of height h = clamp(z - (zc - r), 0, 2r), V = π h² (3r - h) / 3.
double sphere_volume_below(double zc, double r, double z);

// Volume of the sphere between the planes a <= b.
inline double sphere_slab_volume(double zc, double r, double a, double b) {
  return sphere_volume_below(zc, r, b) - sphere_volume_below(zc, r, a);
}

inline double sphere_volume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

}  // namespace chute
