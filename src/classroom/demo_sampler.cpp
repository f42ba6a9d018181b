#include "classroom/demo_sampler.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "measure/regime.hpp"
#include "measure/json_number.hpp"

namespace chute {

namespace {
const char* kHeader = "t,measuring,vx,T,Zc,chi,zeta,phi,H,ke\n";

void csv_row(std::ostream& o, const DemoSample& d) {
  o << d.t << ',' << int(d.measuring) << ',' << d.a.vx << ',' << d.a.T << ',' << d.a.Zc << ',' << d.a.chi << ','
    << d.a.zeta << ',' << d.a.phi << ',' << d.a.H << ',' << d.ke << '\n';
}

using json_out::num;  // (measure/json_number.hpp)
}  // namespace

DemoSampler::DemoSampler(DemoSamplerOptions o, LayerEstimator est)
    : opt_(std::move(o)), est_(std::move(est)), window_(est_, opt_.blocks, 1) {}

void DemoSampler::observe(const Snapshot& s) {
  if (!s.contacts) return;  // Z_c and chi need a record step
  DemoSample d;
  d.t = s.time;
  d.measuring = s.measuring;
  d.a = est_.instant(s);
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.grains.size(); ++i) n += s.grains.fixed[i] ? 0 : 1;
  d.ke = n ? kinetic_energy(s.grains) / double(n) : 0.0;
  series_.push_back(d);
  if (!opt_.live_csv.empty()) {
    // A long run can be watched while it relaxes (the final series.csv replaces this file).
    std::ofstream f(opt_.live_csv, std::ios::app);
    if (series_.size() == 1) f << kHeader;
    csv_row(f, d);
  }
  if (s.measuring) {
    window_.add(s);
    if (!have_first_) e_first_ = s.energy;
    have_first_ = true;
    e_last_ = s.energy;
  }
}

std::string DemoSampler::series_csv() const {
  std::ostringstream o;
  o.precision(8);
  o << kHeader;
  for (const auto& d : series_) csv_row(o, d);
  return o.str();
}

// Relative change between the measuring window's halves (by time): a steady flow's is within
// a few standard errors.
nlohmann::json DemoSampler::drifts() const {
  std::vector<double> t, vx, T;
  for (const auto& d : series_)
    if (d.measuring) {
      t.push_back(d.t);
      vx.push_back(d.a.vx);
      T.push_back(d.a.T);
    }
  if (t.empty()) return nullptr;
  const Drift dv = halves_drift(t, T, vx, t.front(), t.back(), 0.0);
  return {{"vx", num(dv.vx)}, {"T", num(dv.ke)}};
}

void DemoSampler::finish(const Snapshot& s, nlohmann::json& sum) {
  const LayerWindow::Result r = window_.result();
  const auto fields = [](const LayerAverages& a) {
    return nlohmann::json{{"vx", num(a.vx)}, {"T", num(a.T)}, {"Zc", num(a.Zc)}, {"chi", num(a.chi)},
                          {"zeta", num(a.zeta)}, {"phi", num(a.phi)}};
  };
  nlohmann::json& out = sum["demo_sampler"];
  out["averages"] = fields(r.value);
  out["averages_err"] = fields(r.error);
  out["averages_drift"] = drifts();
  out["definition"] = "profile module's depth averages (Eq. (1) per depth bin) pooled over the measuring stages, "
                      "block-jackknife errors (src/measure/layer_averages.cpp)";
  out["averaging_window"] = {{"t_start", r.samples ? num(r.t_start) : nlohmann::json(nullptr)},
                             {"t_end", r.samples ? num(r.t_end) : nlohmann::json(nullptr)},
                             {"samples", r.samples},
                             {"blocks", r.blocks}};
  if (have_first_) {
    const double sl = e_last_.diss_sliding - e_first_.diss_sliding;
    const double no = e_last_.diss_normal - e_first_.diss_normal;
    const double ta = e_last_.diss_tangential - e_first_.diss_tangential;
    const double tot = sl + no + ta;
    out["dissipation_window"] = {{"sliding", sl},
                                 {"normal", no},
                                 {"tangential", ta},
                                 {"gravity_work", e_last_.gravity_work - e_first_.gravity_work},
                                 {"sliding_share", tot > 0 ? sl / tot : 0.0},
                                 {"normal_share", tot > 0 ? no / tot : 0.0},
                                 {"unit", "energy dissipated over the averaging window, m g d"}};
  }
  (void)s;
}

}  // namespace chute
