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

  // One contact (V = Vec3) or a pack of them (V = Vec3T<Pack>). shear is the tangential
  // displacement δ_t, read and advanced (ignored by parts without history).
  template <class V>
  CHUTE_INLINE ContactResultT<V> evaluate(const ContactGeometryT<V>& g, V& shear) const {
    ContactResultT<V> r;
    const auto gamma = damping.gamma(g);
    r.fn = normal.force(g) - gamma * g.vn;  // repulsive positive; may go negative (no clip)
    r.elastic = normal.energy(g);
    r.diss_normal = gamma * g.vn * g.vn * g.dt;
    tangential.apply(g, shear, r.fn, r);
    return r;
  }

  // One contact whose history lives in the contact list (h.shear: 3 doubles, or null).
  CHUTE_INLINE ContactResult evaluate(const ContactGeometry& g, ContactHistory h) const {
    Vec3 s = Vec3::Zero();
    if (history_size > 0 && h.shear) s = Vec3(h.shear[0], h.shear[1], h.shear[2]);
    const ContactResult r = evaluate(g, s);
    if (history_size > 0 && h.shear)
      for (int k = 0; k < 3; ++k) h.shear[k] = s[k];
    return r;
  }
};

}  // namespace chute
