#pragma once
// Normal elastic part: linear (Hookean) spring, F = k_n δ_n.
#include "model/contact_state.hpp"

namespace chute {

struct LinearSpring {
  double k_n;
  template <class G>
  CHUTE_INLINE auto force(const G& g) const { return k_n * g.overlap; }
  template <class G>
  CHUTE_INLINE auto energy(const G& g) const { return 0.5 * k_n * g.overlap * g.overlap; }
};

}  // namespace chute
