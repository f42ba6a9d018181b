#pragma once
// Health of a run: NaN/inf, excessive overlaps, grains escaping below the base or far above
// the flow, and the energy balance (gravity work = Δ(kinetic + rotational + elastic) +
// dissipation). A failed check throws HealthError, which the run command turns into a clear
// message, a saved state and a non-zero exit code.
#include <stdexcept>
#include <string>

#include "measure/observer.hpp"

namespace chute {

struct HealthError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct HealthConfig {
  std::int64_t interval = 1000;   // steps between checks
  double max_overlap = 0.1;       // d: a larger overlap means the step or the stiffness is wrong
  double overlap_rule = 0.01;     // d: rule of thumb for the mean overlap (reported, not fatal)
  double below_base = 1.0;        // d below the base surface a flowing grain may not go
  double max_height = 1000.0;     // d above the base surface a grain may not go
};

// Energy accounts between two moments: what is left when every term is accounted for.
struct EnergyBalance {
  double gravity_work = 0, d_kinetic = 0, d_rotational = 0, d_elastic = 0;
  double diss_normal = 0, diss_tangential = 0, diss_sliding = 0;
  double residual() const {
    return gravity_work - d_kinetic - d_rotational - d_elastic - diss_normal - diss_tangential - diss_sliding;
  }
  // Residual relative to the largest energy that moved.
  double relative_residual() const;
};

class HealthObserver : public Observer {
 public:
  explicit HealthObserver(HealthConfig c) : cfg_(c) {}
  const char* name() const override { return "health"; }
  std::int64_t interval() const override { return cfg_.interval; }
  bool needs_contacts() const override { return true; }
  void observe(const Snapshot& s) override;
  void finish(const Snapshot& s, nlohmann::json& summary) override;
  void save(Archive& a) const override;
  void load(const Archive& a) override;

  const EnergyBalance& balance() const { return bal_; }
  double overlap_mean() const { return n_contacts_ ? sum_overlap_ / n_contacts_ : 0.0; }
  double overlap_max() const { return max_overlap_; }

 private:
  HealthConfig cfg_;
  bool have_origin_ = false;
  double e0_kin_ = 0, e0_rot_ = 0, e0_el_ = 0;
  EnergyTally t0_;
  EnergyBalance bal_;
  double sum_overlap_ = 0, max_overlap_ = 0, n_contacts_ = 0;
  double worst_residual_ = 0;
};

}  // namespace chute
