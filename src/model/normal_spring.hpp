#pragma once
// Normal elastic part: linear (Hookean) spring, F = k_n δ_n.
#include "model/contact_state.hpp"

namespace chute {

struct LinearSpring {
  double k_n;
  double force(const ContactGeometry& g) const { return k_n * g.overlap; }
  double energy(const ContactGeometry& g) const { return 0.5 * k_n * g.overlap * g.overlap; }
};

}  // namespace chute
