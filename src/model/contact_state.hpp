#pragma once
// What one contact law evaluation sees (geometry, kinematics) and what it returns.
// Passed explicitly: parts never share mutable public fields.
#include "model/vec.hpp"

namespace chute {

// Geometry and relative kinematics of one touching pair, computed by the engine.
struct ContactGeometry {
  Vec3 n;          // unit normal, pointing from j to i
  double overlap;  // δ_n > 0
  double meff;     // effective mass m_i m_j / (m_i + m_j) (m_i if j is fixed)
  double vn;       // normal relative velocity (v_i - v_j)·n; negative when approaching
  Vec3 vt;         // tangential relative velocity at the contact point
  double dt;       // time step
};

// The per-contact history owned by the contact list (size set by the tangential part).
struct ContactHistory {
  double* shear = nullptr;  // tangential spring displacement δ_t (3 doubles) or nullptr
};

// What one evaluation produces. Energies are per step (not rates).
struct ContactResult {
  double fn = 0.0;         // signed normal force magnitude along n (elastic + damping)
  Vec3 ft = Vec3::Zero();  // tangential force on i
  bool sliding = false;    // the Coulomb limit was reached this step
  double diss_normal = 0.0;      // energy dissipated by normal damping this step
  double diss_tangential = 0.0;  // by tangential damping
  double diss_sliding = 0.0;     // by Coulomb sliding (spring energy removed by truncation)
  double elastic = 0.0;          // elastic energy stored in the springs after the step
};

}  // namespace chute
