#pragma once
// Contact-model parameters of a run, in the paper's units (d, m, g). Which law parts the
// engine compiles for follows from these: mu == 0 drops the tangential history entirely.
#include <string>

namespace chute {

enum class DampingKind { Restitution, PerMass, None };

struct ModelParams {
  double k_n = 5.6e6;       // normal stiffness, mg/d
  double k_t = 1.6e6;       // tangential stiffness, mg/d
  double e_n = 0.88;        // target normal restitution (Restitution damping)
  double gamma_n = 0.0;     // per unit effective mass (PerMass damping), sqrt(g/d)
  double gamma_t = 0.0;     // tangential damping per unit effective mass, sqrt(g/d)
  double mu = 0.5;          // grain–grain friction
  DampingKind damping = DampingKind::Restitution;
  double dt = 1e-4;         // time step, sqrt(d/g)

  bool frictional() const { return mu > 0.0; }
  int history_size() const { return frictional() ? 3 : 0; }
};

const char* to_string(DampingKind k);

}  // namespace chute
