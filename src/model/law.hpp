#pragma once
// A contact law composed of parts (normal spring, damping, tangential). The engine's force
// loop is instantiated for one Law type, so a scene compiles to exactly the parts it uses.
#include "model/contact_state.hpp"
#include "model/damping.hpp"
#include "model/normal_spring.hpp"
#include "model/tangential.hpp"

namespace chute {

template <class Normal, class Damping, class Tangential>
struct Law {
  Normal normal;
  Damping damping;
  Tangential tangential;
  static constexpr int history_size = Tangential::history_size;

  ContactResult evaluate(const ContactGeometry& g, ContactHistory h) const {
    ContactResult r;
    const double gamma = damping.gamma(g);
    r.fn = normal.force(g) - gamma * g.vn;  // repulsive positive; may go negative (no clip)
    r.elastic = normal.energy(g);
    r.diss_normal = gamma * g.vn * g.vn * g.dt;
    tangential.apply(g, h, r.fn, r);
    return r;
  }
};

}  // namespace chute
