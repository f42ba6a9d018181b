#include "measure/profile_observer.hpp"
#include "measure/json_number.hpp"

#include <cmath>
#include <stdexcept>


namespace chute {

ProfileObserver::ProfileObserver(ProfileOptions o, const TimeSeriesObserver* series)
    : opt_(std::move(o)), series_(series), acc_(chan::count(opt_.sampler.n_hist), opt_.blocks, opt_.block_samples) {
  theta_deg_ = opt_.est.theta_deg;
}

void ProfileObserver::observe(const Snapshot& s) {
  if (!s.measuring) return;
  theta_deg_ = s.theta_deg;
  sample_profiles(s, opt_.sampler, sample_);
  acc_.add(sample_, s.time, s.energy);
}

EstimatorContext ProfileObserver::estimator_context() const {
  EstimatorContext ctx = opt_.est;
  ctx.theta_deg = theta_deg_;
  ctx.n_hist = opt_.sampler.n_hist;
  ctx.bins = opt_.sampler.bins;
  return ctx;
}

ProfileReport ProfileObserver::report_from(std::size_t from, const RegimeVerdict& v, bool steady) const {
  ProfileReport r;
  r.verdict = v;
  const auto& ch = acc_.chunks();
  if (from >= ch.size()) return r;
  r.has_data = true;
  r.from_chunk = from;
  r.blocks = ch.size() - from;
  r.from_steady_onset = steady;
  r.t_start = ch[from].t_first;
  r.t_end = ch.back().t_last;
  r.theta_deg = theta_deg_;
  const EstimatorContext ctx = estimator_context();
  const Estimate e = jackknife(ch, from, [&](const ProfileSums& s) { return flatten(estimate_profiles(s, ctx)); });
  const ProfileSums all = acc_.total(from);
  r.samples = all.samples;
  r.value = estimate_profiles(all, ctx);
  r.error = unflatten(e.error, r.value);
  const double dt = r.t_end - r.t_start;
  if (dt > 0) {
    const EnergyTally &a = ch[from].tally_first, &b = ch.back().tally_last;
    const double k = 1.0 / (dt * ctx.area);
    r.exact_sliding = (b.diss_sliding - a.diss_sliding) * k;
    r.exact_normal = (b.diss_normal - a.diss_normal) * k;
    r.exact_tangential = (b.diss_tangential - a.diss_tangential) * k;
    r.exact_gravity = (b.gravity_work - a.gravity_work) * k;
  } else {
    r.exact_sliding = r.exact_normal = r.exact_tangential = r.exact_gravity = NAN;
  }
  return r;
}

ProfileReport ProfileObserver::report() const {
  RegimeVerdict v;
  v.regime = Regime::Transient;
  v.reason = "no time series";
  v.steady_onset = NAN;
  if (series_) v = series_->final_verdict();
  std::size_t from = 0;
  bool steady = false;
  const std::size_t n = acc_.chunks().size();
  // An adaptive measurement (converge_tol > 0) ended because the errors over its whole window
  // were small enough, after a relaxation judged by the stronger trend test: its averages are
  // those of that window. Trimming it to the halves test's steady onset would report other
  // numbers than the stopping rule judged, and in a noisy flow (a thin pile near θ_stop fails
  // the halves test in many windows) keep only the last two blocks.
  const bool trim = opt_.wait_steady && !(opt_.converge_tol > 0);
  if (trim && v.regime == Regime::Steady && std::isfinite(v.steady_onset)) {
    from = acc_.first_chunk_from(v.steady_onset);
    // Keep at least two blocks so that errors exist.
    if (n >= 2 && from > n - 2) from = n - 2;
    steady = true;
  }
  ProfileReport r = report_from(from, v, steady);
  if (!r.has_data) return r;
  const EstimatorContext ctx = estimator_context();
  r.drift = chunk_trend(acc_.chunks(), from, [&](const ProfileSums& s) {
    const Derived d = estimate_profiles(s, ctx).der;
    return std::vector<double>{d.phi, d.vx, d.T, d.Zc, d.chi};
  });
  for (auto* v : {&r.drift.slope, &r.drift.error})
    for (double& x : *v) x *= 1000.0;
  return r;
}

bool ProfileObserver::converged() const {
  if (!(opt_.converge_tol > 0)) return false;
  if (static_cast<int>(acc_.chunks().size()) < opt_.blocks) return false;
  RegimeVerdict v;
  v.steady_onset = NAN;
  const ProfileReport r = report_from(0, v, false);
  if (!r.has_data) return false;
  for (double Derived::*m : {&Derived::phi, &Derived::vx, &Derived::T, &Derived::Zc, &Derived::chi}) {
    const double val = r.value.der.*m, err = r.error.der.*m;
    if (!std::isfinite(err) || !(std::fabs(val) > 0) || err > opt_.converge_tol * std::fabs(val)) return false;
  }
  return true;
}

void ProfileObserver::finish(const Snapshot& s, nlohmann::json& summary) {
  add_profile_summary(report(), opt_, summary);
}

void ProfileObserver::save(Archive& a) const {
  acc_.save(a, "");
  a.put("theta_deg", {theta_deg_});
}

void ProfileObserver::load(const Archive& a) {
  acc_.load(a, "");
  const auto th = a.get("theta_deg");
  if (th.size() != 1) throw std::runtime_error("profile checkpoint: bad theta_deg");
  theta_deg_ = th[0];
}

namespace {
using json_out::num;  // (measure/json_number.hpp)
}  // namespace

void add_profile_summary(const ProfileReport& r, const ProfileOptions& o, nlohmann::json& sum) {
  sum["H_nominal"] = o.est.h_nominal;
  sum["averaging_window"] = {{"t_start", r.has_data ? num(r.t_start) : nullptr},
                             {"t_end", r.has_data ? num(r.t_end) : nullptr},
                             {"samples", r.samples},
                             {"blocks", r.blocks},
                             {"from_steady_onset", r.from_steady_onset}};
  if (!r.has_data) return;
  const Derived &d = r.value.der, &e = r.error.der;
  sum["averages"] = {{"phi", num(d.phi)}, {"vx", num(d.vx)}, {"T", num(d.T)},
                     {"Zc", num(d.Zc)},   {"chi", num(d.chi)}, {"zeta", num(d.zeta)}};
  sum["averages_err"] = {{"phi", num(e.phi)}, {"vx", num(e.vx)}, {"T", num(e.T)},
                         {"Zc", num(e.Zc)},   {"chi", num(e.chi)}, {"zeta", num(e.zeta)}};
  const char* names[] = {"phi", "vx", "T", "Zc", "chi"};
  sum["averages_drift"] = nlohmann::json::object();
  sum["averages_drift_err"] = nlohmann::json::object();
  for (std::size_t q = 0; q < r.drift.slope.size() && q < 5; ++q) {
    sum["averages_drift"][names[q]] = num(r.drift.slope[q]);
    sum["averages_drift_err"][names[q]] = num(r.drift.error[q]);
  }
  sum["bagnold"] = {{"A", num(d.bagnold_A)}, {"r2", num(d.bagnold_r2)}, {"A_err", num(e.bagnold_A)},
                    {"H", num(d.bagnold_H)}, {"H_source", o.est.bagnold_nominal ? "nominal" : "measured"}};
  sum["H_measured"] = num(d.H_measured);
  sum["H_measured_err"] = num(e.H_measured);
  sum["phi_bulk"] = num(d.phi_bulk);
  sum["T_max_z"] = num(d.T_max_z);
  sum["T_max_z_err"] = num(e.T_max_z);
  sum["dissipation"] = {
      {"sliding", num(d.diss_sliding)},
      {"normal", num(d.diss_normal)},
      {"tangential", num(d.diss_tangential)},
      {"gravity_power", num(d.gravity_power)},
      {"residual", num(d.residual)},
      {"residual_rel", num(d.residual_rel)},
      {"gravity_power_direct", num(d.gravity_power_direct)},
      {"errors", {{"sliding", num(e.diss_sliding)}, {"normal", num(e.diss_normal)},
                  {"tangential", num(e.diss_tangential)}, {"gravity_power", num(e.gravity_power)},
                  {"residual", num(e.residual)}}},
      {"exact", {{"sliding", num(r.exact_sliding)}, {"normal", num(r.exact_normal)},
                 {"tangential", num(r.exact_tangential)}, {"gravity_work_rate", num(r.exact_gravity)}}},
      {"unit", "m g^(3/2) d^(-3/2) (power per unit base area)"}};
  sum["rheology"] = {{"mu_eff", num(d.mu_eff)},
                     {"tan_theta", std::tan(r.theta_deg * M_PI / 180.0)},
                     {"mu_eff_err", num(e.mu_eff)},
                     {"I_bulk", num(d.I_bulk)},
                     {"I_bulk_err", num(e.I_bulk)},
                     {"chi_I_exponent", num(d.chi_I_exponent)},
                     {"chi_I_exponent_err", num(e.chi_I_exponent)},
                     {"bulk", {num(d.z_bulk_lo), num(d.z_bulk_hi)}}};
}

}  // namespace chute
