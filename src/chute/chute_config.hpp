#pragma once
// The chute as one configuration object: box, grain sizes, contact model, base recipe,
// protocol. Built from a scene by the app layer; the chute code never reads TOML.
#include <cstdint>
#include <string>
#include <vector>

#include "chute/protocol.hpp"
#include "engine/box.hpp"
#include "engine/model_params.hpp"
#include "engine/pair_list.hpp"

namespace chute {

struct BaseRecipe {
  double depth = 3.0;        // d below the top layer
  double pack_height = 7.0;  // d of the poured packing
  double k_n = 2e4, e_n = 0.3, mu = 0.5;
  double settle_ke = 1e-6;   // per grain, mgd
  double max_time = 200.0;
};

struct ChuteConfig {
  Box box;
  double h_nominal = 20.0;   // H/d = N d² / (lx ly)
  double d_min = 0.9, d_max = 1.1;
  ModelParams model;
  double t_contact = 0.0;    // t_c of a mean pair, sqrt(d/g)
  BaseRecipe base;
  std::vector<Stage> stages;
  NeighborOptions neighbor;
  std::uint64_t seed = 1;

  double density() const;                 // mean mass 1
  std::size_t flowing_count() const;      // N from h_nominal
};

// Time-step facts of a model for grains in [d_min, d_max] (unit mean mass).
struct StepLimits {
  double t_contact_mean;  // t_c of a pair of mean grains
  double t_contact_min;   // shortest t_c: two smallest grains
  double dt_stable;       // stability bound of the stiffest, lightest pair
};
StepLimits step_limits(const ModelParams& m, double d_min, double d_max);

// γ_n per unit effective mass giving restitution e for a pair of mean grains (meff = 1/2).
double gamma_per_mass_for(double k_n, double e_n);

}  // namespace chute
