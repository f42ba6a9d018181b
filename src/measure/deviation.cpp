#include "measure/deviation.hpp"

#include <cmath>

#include "measure/profile_estimators.hpp"

namespace chute {

int Deviation::significant() const {
  if (!std::isfinite(dev) || !std::isfinite(sigma)) return -1;
  return std::abs(dev) > kSignificance * sigma ? 1 : 0;
}

const std::vector<std::string>& deviation_averages() {
  static const std::vector<std::string> n = {"phi", "vx", "T", "Zc", "chi", "zeta", "bagnold_A"};
  return n;
}

std::vector<Deviation> average_deviations(const RunTable& t, std::size_t run, std::size_t ref) {
  std::vector<Deviation> out;
  for (const auto& name : deviation_averages()) {
    Deviation d;
    d.observable = name;
    const int c = t.column(name), ce = t.column(name + "_err");
    if (c < 0) throw RunTableError("the run table has no column '" + name + "'");
    d.value = t.values[run][c];
    d.ref = t.values[ref][c];
    const double e = ce < 0 ? NAN : t.values[run][ce], er = ce < 0 ? NAN : t.values[ref][ce];
    const double scale = std::abs(d.ref);
    d.dev = scale > 0 ? (d.value - d.ref) / scale : NAN;
    d.sigma = scale > 0 ? std::sqrt(e * e + er * er) / scale : NAN;
    out.push_back(d);
  }
  return out;
}

std::vector<std::string> profile_deviation_names() {
  std::vector<std::string> n;
  for (const auto& f : profile_fields()) {
    const std::string s = f.name;
    if (s == "z" || s == "vy" || s == "vz" || s == "n_grains" || s == "n_contacts") continue;
    n.push_back(s);
  }
  return n;
}

Deviation profile_deviation(const std::string& name, const RunProfiles& run, const RunProfiles& ref, double z_lo,
                            double z_hi) {
  Deviation d;
  d.observable = name;
  d.value = d.ref = NAN;
  auto it = run.value.find(name), ir = ref.value.find(name);
  if (it == run.value.end() || ir == ref.value.end()) {
    d.dev = d.sigma = NAN;
    return d;
  }
  const auto &v = it->second, &e = run.error.at(name), &vr = ir->second, &er = ref.error.at(name);
  // Bin widths agree when the scenes' profile settings do; a bin is matched by its centre.
  const double tol = ref.z.size() > 1 ? 0.25 * std::abs(ref.z[1] - ref.z[0]) : 1e-9;
  double sum_d2 = 0, sum_ref2 = 0, sum_noise = 0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < ref.z.size(); ++i) {
    const double z = ref.z[i];
    if (!(z >= z_lo && z <= z_hi)) continue;
    while (j < run.z.size() && run.z[j] < z - tol) ++j;
    if (j >= run.z.size() || std::abs(run.z[j] - z) > tol) continue;
    if (!std::isfinite(v[j]) || !std::isfinite(vr[i])) continue;
    sum_d2 += (v[j] - vr[i]) * (v[j] - vr[i]);
    sum_ref2 += vr[i] * vr[i];
    sum_noise += e[j] * e[j] + er[i] * er[i];  // NaN errors make σ unknown
    ++d.bins;
  }
  d.dev = d.bins && sum_ref2 > 0 ? std::sqrt(sum_d2 / sum_ref2) : NAN;
  d.sigma = d.bins && sum_ref2 > 0 ? std::sqrt(sum_noise / sum_ref2) : NAN;
  return d;
}

}  // namespace chute
