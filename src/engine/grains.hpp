#pragma once
// Grain data as a structure of arrays: one array per field, in the order the loops read them.
// Base grains are ordinary entries with fixed = 1 (infinite mass, never moved).
#include <cstdint>
#include <vector>

#include "model/vec.hpp"

namespace chute {

struct Grains {
  std::vector<Vec3> x, v, w;          // position, velocity, angular velocity
  std::vector<Vec3> f, t;             // force and torque of the last evaluation
  std::vector<double> r, m;           // radius, mass
  std::vector<double> inv_m, inv_I;   // 0 for fixed grains
  std::vector<std::uint8_t> fixed;    // 1 = frozen base grain
  std::vector<std::int32_t> id;       // stable identity (0..N-1), survives reordering
  std::vector<std::int32_t> image_x, image_y;  // periodic wraps, for unwrapped positions

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  // Append one grain with density rho (mass and inertia derived), returns its index.
  std::size_t add(const Vec3& pos, double radius, double rho, bool is_fixed);
  // Reorder every array by perm (new index k holds old perm[k]).
  void permute(const std::vector<std::int32_t>& perm);
  std::size_t count_fixed() const;
};

// Density giving mean mass 1 for diameters uniform in [d_min, d_max] (mean of d³).
double density_for_unit_mean_mass(double d_min, double d_max);

}  // namespace chute
