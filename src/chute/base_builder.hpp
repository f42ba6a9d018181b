#pragma once
// The bumpy base, as the paper builds it: pour a static packing at θ = 0, keep every grain
// whose centre lies within `depth` below the top layer, freeze them.
#include <functional>
#include <random>

#include "chute/chute_config.hpp"
#include "engine/grains.hpp"

namespace chute {

struct BaseResult {
  Grains base;           // fixed grains only
  double z_top_layer;    // the packing's top layer (mean of column maxima)
  double settle_time;    // pouring time actually simulated
  double final_ke;       // per grain at the end of pouring
};

// progress(t, ke_per_grain) is called now and then while pouring.
BaseResult build_base(const ChuteConfig& cfg, int threads,
                      const std::function<void(double, double)>& progress = {});

// Height of the base surface used as z = 0 of profiles: mean of the tops (z + r) of the base
// grains that are highest in their column (column side ≈ 1 d).
double base_surface_height(const Grains& g, const Box& box);

// Adds the flowing grains on a loose lattice above the base.
void add_flowing_grains(Grains& g, const ChuteConfig& cfg, std::mt19937_64& rng);

}  // namespace chute
