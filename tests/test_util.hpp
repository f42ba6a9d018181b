#pragma once
// Small builders shared by the engine tests.
#include <cmath>
#include <random>

#include "engine/engine.hpp"

namespace chute::tu {

inline ModelParams model(double k_n, double e_n, double mu, DampingKind d = DampingKind::Restitution) {
  ModelParams m;
  m.k_n = k_n;
  m.k_t = 2.0 / 7.0 * k_n;
  m.e_n = e_n;
  m.mu = mu;
  m.damping = d;
  return m;
}

inline EngineOptions options(int threads = 1, double skin = 0.2) {
  EngineOptions o;
  o.threads = threads;
  o.neighbor.skin = skin;
  return o;
}

// N grains with random positions (no overlap) and velocities in an lx × ly × lz periodic box.
inline Grains random_gas(std::size_t n, double lx, double ly, double lz, double speed, unsigned seed,
                         double d_min = 0.9, double d_max = 1.1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Grains g;
  const double rho = density_for_unit_mean_mass(d_min, d_max);
  Box box{lx, ly};
  std::size_t tries = 0;
  while (g.size() < n && ++tries < 1000000) {
    Vec3 p(lx * u(rng), ly * u(rng), 0.6 + (lz - 1.2) * u(rng));
    const double r = 0.5 * (d_min + (d_max - d_min) * u(rng));
    bool ok = true;
    for (std::size_t k = 0; k < g.size() && ok; ++k)
      ok = box.min_image(p - g.x[k]).norm() > r + g.r[k] + 0.01;
    if (!ok) continue;
    const auto i = g.add(p, r, rho, false);
    g.v[i] = Vec3(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1) * speed;
  }
  return g;
}

}  // namespace chute::tu
