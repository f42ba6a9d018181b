#pragma once
// The engine's read-only view at a step: grains, box, time, gravity, and (on record steps) every
// touching contact with its forces and sliding flag exactly as the force law produced them.
// (Observers read it inside a measure/snapshot.hpp Snapshot, with the chute's context.)
#include <cstdint>
#include <string>
#include <vector>

#include "engine/box.hpp"
#include "engine/grains.hpp"
#include "engine/model_params.hpp"

namespace chute {

struct ContactRecord {
  std::int32_t i, j;       // grain indices (into Snapshot::grains, not ids)
  std::int8_t sx, sy;      // periodic image of j seen from i: x_j + (sx lx, sy ly, 0)
  std::uint8_t sliding;    // Coulomb limit reached this step (exact, from the force law)
  double fn;               // normal force on i along n (elastic + damping)
  Vec3 n;                  // unit normal from j to i
  Vec3 ft;                 // tangential force on i
  double overlap;          // δ_n
  Vec3 point;              // contact point, in i's frame (may lie just outside the box)
  double power_sliding;    // dissipation rate by Coulomb sliding at this contact
  double power_normal;     // by normal damping
  double power_tangential; // by tangential damping
};

// Running energy accounts, integrated from the first step of the run.
struct EnergyTally {
  double gravity_work = 0.0;     // ∫ Σ m g·v dt
  double diss_normal = 0.0;      // normal damping
  double diss_tangential = 0.0;  // tangential damping
  double diss_sliding = 0.0;     // Coulomb sliding
};

struct EngineView {
  const Grains& grains;
  const Box& box;
  const ModelParams& model;
  double time;                 // sqrt(d/g)
  std::int64_t step;
  Vec3 gravity;                // body force per unit mass
  const std::vector<ContactRecord>* contacts;  // the last record step's (current on record steps)
  const EnergyTally& energy;
  double elastic_energy;       // stored in the springs (valid on record steps)
};

double kinetic_energy(const Grains& g);     // translational, flowing grains
double rotational_energy(const Grains& g);

}  // namespace chute
