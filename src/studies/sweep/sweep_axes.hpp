#pragma once
// The [[vary]] axes and the [bisect] table of a sweep file (docs/sweeps.md, "Axes", "Chains",
// "Bisection"), read and checked; SceneError names the key and the value.
#include <cstddef>

#include <toml++/toml.h>

#include "studies/sweep/sweep_spec.hpp"

namespace chute {

// vary[idx]: key, keys or zip; values or range; name, labels; chain and start.
SweepAxis parse_axis(const toml::table& t, std::size_t idx);
// [bisect] (sweep_bisect.hpp): the keys that hold the angle, the range and the final width;
// disabled when n is null.
BisectSpec parse_bisect(const toml::node* n);

}  // namespace chute
