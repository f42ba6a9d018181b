#pragma once
// Placing grains: loose random lattice fills (no overlaps) that gravity then packs.
#include <cstdint>
#include <random>

#include "engine/box.hpp"
#include "engine/grains.hpp"

namespace chute {

struct FillSpec {
  std::size_t count;
  double z0;                  // lowest grain centre
  double d_min, d_max, rho;
  double speed = 0.1;         // random initial velocity components in [-speed, speed]
};

// Appends `count` flowing grains on a jittered lattice above z0, diameters uniform in
// [d_min, d_max]. Returns the highest centre placed.
double fill_lattice(Grains& g, const Box& box, const FillSpec& spec, std::mt19937_64& rng);

// A temporary floor of fixed unit grains on a square grid at z = 0 (for pouring the base).
void add_floor(Grains& g, const Box& box, double rho);

}  // namespace chute
