#pragma once
// What one contact law evaluation sees (geometry, kinematics) and what it returns.
// Passed explicitly: parts never share mutable public fields. Templated on the 3-vector type:
// Vec3 (Eigen) for one contact, Vec3T<Pack> for a pack of contacts (see lanes.hpp).
#include "model/lanes.hpp"

namespace chute {

// Geometry and relative kinematics of one touching pair, computed by the engine.
template <class V>
struct ContactGeometryT {
  using T = scalar_of<V>;
  V n;        // unit normal, pointing from j to i
  T overlap;  // δ_n > 0
  T meff;     // effective mass m_i m_j / (m_i + m_j) (m_i if j is fixed)
  T vn;       // normal relative velocity (v_i - v_j)·n; negative when approaching
  V vt;       // tangential relative velocity at the contact point
  double dt;  // time step (0 when evaluating without advancing the springs)
};
using ContactGeometry = ContactGeometryT<Vec3>;

// The per-contact history owned by the contact list (size set by the tangential part).
struct ContactHistory {
  double* shear = nullptr;  // tangential spring displacement δ_t (3 doubles) or nullptr
};

// What one evaluation produces. Energies are per step (not rates).
template <class V>
struct ContactResultT {
  using T = scalar_of<V>;
  T fn = T(0.0);                           // signed normal force along n (elastic + damping)
  V ft = V::Zero();                        // tangential force on i
  mask_of<T> sliding = mask_of<T>(false);  // the Coulomb limit was reached this step
  T diss_normal = T(0.0);      // energy dissipated by normal damping this step
  T diss_tangential = T(0.0);  // by tangential damping
  T diss_sliding = T(0.0);     // by Coulomb sliding (spring energy removed by truncation)
  T elastic = T(0.0);          // elastic energy stored in the springs after the step
};
using ContactResult = ContactResultT<Vec3>;

}  // namespace chute
