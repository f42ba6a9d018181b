#include "chute/packing.hpp"

#include <algorithm>
#include <cmath>

namespace chute {

double fill_lattice(Grains& g, const Box& box, const FillSpec& spec, std::mt19937_64& rng) {
  const double a = spec.d_max * 1.08;  // spacing: no two grains can touch
  const int nx = std::max(1, static_cast<int>(std::floor(box.lx / a)));
  const int ny = std::max(1, static_cast<int>(std::floor(box.ly / a)));
  const double ax = box.lx / nx, ay = box.ly / ny;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double jitter = 0.5 * (std::min(ax, ay) - spec.d_max) * 0.9;
  double ztop = spec.z0;
  for (std::size_t k = 0; k < spec.count; ++k) {
    const std::size_t layer = k / (static_cast<std::size_t>(nx) * ny);
    const std::size_t in = k % (static_cast<std::size_t>(nx) * ny);
    const double d = spec.d_min + (spec.d_max - spec.d_min) * u01(rng);
    Vec3 p((in % nx + 0.5) * ax + jitter * (2 * u01(rng) - 1),
           (in / nx + 0.5) * ay + jitter * (2 * u01(rng) - 1), spec.z0 + layer * a);
    const auto i = g.add(p, 0.5 * d, spec.rho, false);
    for (int c = 0; c < 3; ++c) g.v[i][c] = spec.speed * (2 * u01(rng) - 1);
    ztop = std::max(ztop, p.z());
  }
  return ztop;
}

void add_floor(Grains& g, const Box& box, double rho) {
  const int nx = std::max(1, static_cast<int>(std::lround(box.lx))),
            ny = std::max(1, static_cast<int>(std::lround(box.ly)));
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy)
      g.add(Vec3((ix + 0.5) * box.lx / nx, (iy + 0.5) * box.ly / ny, 0.0), 0.5, rho, true);
}

}  // namespace chute
