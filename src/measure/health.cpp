#include "measure/health.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace chute {

double EnergyBalance::relative_residual() const {
  const double scale = std::max({std::fabs(gravity_work), std::fabs(d_kinetic), std::fabs(d_elastic),
                                 diss_normal + diss_tangential + diss_sliding, 1e-300});
  return residual() / scale;
}

namespace {
std::string where(const Snapshot& s, std::size_t i) {
  std::ostringstream o;
  o << "grain id " << s.grains.id[i] << " at t = " << s.time << " (step " << s.step << ", stage "
    << s.stage << ")";
  return o.str();
}
}  // namespace

void HealthObserver::observe(const Snapshot& s) {
  const Grains& g = s.grains;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!std::isfinite(g.x[i].squaredNorm()) || !std::isfinite(g.v[i].squaredNorm()) ||
        !std::isfinite(g.w[i].squaredNorm()))
      throw HealthError("non-finite position or velocity of " + where(s, i) +
                        ": the time step is unstable for this stiffness (lower time.dt or raise time.n_c)");
    if (g.fixed[i]) continue;
    const double h = g.x[i].z() - s.z_base;
    if (h < -cfg_.below_base)
      throw HealthError(where(s, i) + " is " + std::to_string(-h) +
                        " d below the base surface: it went through the base (grains too soft or too fast)");
    if (h > cfg_.max_height)
      throw HealthError(where(s, i) + " is " + std::to_string(h) + " d above the base surface (health.max_height = " +
                        std::to_string(cfg_.max_height) + "): it escaped from the flow");
  }
  if (s.contacts) {
    for (const auto& c : *s.contacts) {
      const double d = c.overlap / (g.r[c.i] + g.r[c.j]);  // in units of the pair's mean diameter
      sum_overlap_ += d;
      n_contacts_ += 1;
      if (d > max_overlap_) max_overlap_ = d;
      if (d > cfg_.max_overlap)
        throw HealthError("overlap of " + std::to_string(d) + " d between grain ids " + std::to_string(g.id[c.i]) +
                          " and " + std::to_string(g.id[c.j]) + " at t = " + std::to_string(s.time) +
                          " exceeds health.max_overlap = " + std::to_string(cfg_.max_overlap) +
                          ": grains too soft for this flow, or the time step too large");
    }
  }
  const double kin = kinetic_energy(g), rot = rotational_energy(g), el = s.contacts ? s.elastic_energy : 0.0;
  if (!have_origin_) {
    have_origin_ = true;
    e0_kin_ = kin;
    e0_rot_ = rot;
    e0_el_ = el;
    t0_ = s.energy;
    return;
  }
  bal_.gravity_work = s.energy.gravity_work - t0_.gravity_work;
  bal_.d_kinetic = kin - e0_kin_;
  bal_.d_rotational = rot - e0_rot_;
  bal_.d_elastic = el - e0_el_;
  bal_.diss_normal = s.energy.diss_normal - t0_.diss_normal;
  bal_.diss_tangential = s.energy.diss_tangential - t0_.diss_tangential;
  bal_.diss_sliding = s.energy.diss_sliding - t0_.diss_sliding;
  worst_residual_ = std::max(worst_residual_, std::fabs(bal_.relative_residual()));
}

void HealthObserver::finish(const Snapshot&, nlohmann::json& summary) {
  summary["health"] = {
      {"energy_residual", bal_.relative_residual()},
      {"energy_residual_worst", worst_residual_},
      {"overlap_mean", overlap_mean()},
      {"overlap_max", overlap_max()},
      {"overlap_rule", cfg_.overlap_rule},
      {"overlap_rule_ok", overlap_mean() <= cfg_.overlap_rule},
      {"energy", {{"gravity_work", bal_.gravity_work}, {"d_kinetic", bal_.d_kinetic},
                  {"d_rotational", bal_.d_rotational}, {"d_elastic", bal_.d_elastic},
                  {"diss_normal", bal_.diss_normal}, {"diss_tangential", bal_.diss_tangential},
                  {"diss_sliding", bal_.diss_sliding}}}};
}

void HealthObserver::save(Archive& a) const {
  a.put("origin", {have_origin_ ? 1.0 : 0.0, e0_kin_, e0_rot_, e0_el_, t0_.gravity_work, t0_.diss_normal,
                   t0_.diss_tangential, t0_.diss_sliding});
  a.put("overlaps", {sum_overlap_, max_overlap_, n_contacts_, worst_residual_});
  a.put("balance", {bal_.gravity_work, bal_.d_kinetic, bal_.d_rotational, bal_.d_elastic, bal_.diss_normal,
                    bal_.diss_tangential, bal_.diss_sliding});
}

void HealthObserver::load(const Archive& a) {
  const auto o = a.get("origin"), v = a.get("overlaps"), b = a.get("balance");
  if (o.size() != 8 || v.size() != 4 || b.size() != 7) throw std::runtime_error("health: bad checkpoint record");
  have_origin_ = o[0] != 0;
  e0_kin_ = o[1]; e0_rot_ = o[2]; e0_el_ = o[3];
  t0_.gravity_work = o[4]; t0_.diss_normal = o[5]; t0_.diss_tangential = o[6]; t0_.diss_sliding = o[7];
  sum_overlap_ = v[0]; max_overlap_ = v[1]; n_contacts_ = v[2]; worst_residual_ = v[3];
  bal_ = EnergyBalance{b[0], b[1], b[2], b[3], b[4], b[5], b[6]};
}

}  // namespace chute
