#pragma once
// A small constructed state for the render and VTK output tests: grains and contacts set by
// hand, with a Snapshot view of them, as the engine would hand it to an observer.
#include <string>
#include <vector>

#include "chute/incline.hpp"
#include "measure/snapshot.hpp"

namespace chute::testing {

struct ConstructedState {
  Grains grains;
  Box box;
  ModelParams model;
  std::vector<ContactRecord> contacts;
  EnergyTally energy;
  double time = 12.5, theta_deg = 24.0, z_base = 0.0;
  std::int64_t step = 125000;

  Snapshot snapshot() const {
    return Snapshot{{grains, box, model, time, step, incline_gravity(theta_deg), &contacts, energy, 0.0},
                    theta_deg, z_base, "test", true};
  }
  std::size_t add(double x, double y, double z, double r, bool fixed) {
    return grains.add(Vec3(x, y, z), r, 1.9, fixed);
  }
  // A contact between i and j (j's image shifted by sx, sy boxes) with the given forces.
  void touch(int i, int j, bool sliding, double fn, double ft, int sx = 0, int sy = 0) {
    ContactRecord c{};
    c.i = i;
    c.j = j;
    c.sx = std::int8_t(sx);
    c.sy = std::int8_t(sy);
    c.sliding = sliding;
    c.fn = fn;
    const Vec3 d = grains.x[i] - (grains.x[j] + Vec3(sx * box.lx, sy * box.ly, 0));
    c.n = d.normalized();
    c.ft = Vec3(0, ft, 0);
    c.overlap = grains.r[i] + grains.r[j] - d.norm();
    c.point = grains.x[i] - (grains.r[i] - 0.5 * c.overlap) * c.n;
    contacts.push_back(c);
  }
};

// Six grains on a small base: A–B touch and slide, C–D touch and stick, E touches nothing,
// F is a base grain. Spread along x so that none hides another in the default view.
struct SixGrains : ConstructedState {
  int A, B, C, D, E, F;
  SixGrains() {
    box.lx = 12.0;
    box.ly = 6.0;
    model.mu = 0.5;
    model.k_n = 5.6e3;
    F = int(add(6.0, 3.0, 0.5, 0.5, true));
    A = int(add(1.5, 3.0, 3.0, 0.5, false));
    B = int(add(2.48, 3.0, 3.0, 0.5, false));
    C = int(add(5.5, 3.0, 3.0, 0.5, false));
    D = int(add(6.48, 3.0, 3.0, 0.5, false));
    E = int(add(10.0, 3.0, 3.0, 0.5, false));
    grains.v[A] = Vec3(1.0, 0.0, 0.1);
    grains.w[B] = Vec3(0.0, -2.0, 0.0);
    touch(A, B, true, 2.0, 1.0);     // |F_t| = mu |F_n|: sliding
    touch(C, D, false, 4.0, 0.5);    // mobilised 0.25: sticking
  }
};

}  // namespace chute::testing
