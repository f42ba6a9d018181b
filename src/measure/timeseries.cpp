#include "measure/timeseries.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "model/number_text.hpp"

namespace chute {

const std::vector<std::string>& timeseries_columns() {
  static const std::vector<std::string> c = {"t",     "stage",  "ke",  "vx_mean",   "theta",
                                             "measuring", "ke_rot", "z_com", "zc", "chi",
                                             "e_elastic", "w_gravity", "e_dissipated"};
  return c;
}

int TimeSeries::stage_index(const std::string& name) {
  for (std::size_t k = 0; k < stage_names.size(); ++k)
    if (stage_names[k] == name) return static_cast<int>(k);
  stage_names.push_back(name);
  return static_cast<int>(stage_names.size() - 1);
}

void TimeSeries::append(const Snapshot& s) {
  const Grains& g = s.grains;
  double n = 0, m = 0, mvx = 0, mz = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.fixed[i]) continue;
    n += 1;
    m += g.m[i];
    mvx += g.m[i] * g.v[i].x();
    mz += g.m[i] * (g.x[i].z() - s.z_base);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double per = n > 0 ? 1.0 / n : nan;
  t.push_back(s.time);
  theta.push_back(s.theta_deg);
  ke.push_back(kinetic_energy(g) * per);
  ke_rot.push_back(rotational_energy(g) * per);
  vx_mean.push_back(m > 0 ? mvx / m : nan);
  z_com.push_back(m > 0 ? mz / m : nan);
  double zc_v = nan, chi_v = nan, el = nan;
  if (s.contacts) {
    double ends = 0, cont = 0, sl = 0;
    for (const auto& c : *s.contacts) {
      const int flowing_ends = !g.fixed[c.i] + !g.fixed[c.j];
      if (!flowing_ends) continue;
      ends += flowing_ends;
      cont += 1;
      sl += c.sliding ? 1 : 0;
    }
    zc_v = ends * per;
    chi_v = cont > 0 ? sl / cont : nan;
    el = s.elastic_energy * per;
  }
  zc.push_back(zc_v);
  chi.push_back(chi_v);
  e_elastic.push_back(el);
  w_gravity.push_back(s.energy.gravity_work * per);
  e_dissipated.push_back((s.energy.diss_normal + s.energy.diss_tangential + s.energy.diss_sliding) * per);
  stage.push_back(stage_index(s.stage));
  measuring.push_back(s.measuring ? 1 : 0);
}

void TimeSeries::range(double from, double to, std::size_t* first, std::size_t* last) const {
  *first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), from) - t.begin());
  *last = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), to) - t.begin());
  if (*last < *first) *last = *first;
}

std::string TimeSeries::csv() const {
  std::ostringstream o;
  const auto& cols = timeseries_columns();
  for (std::size_t c = 0; c < cols.size(); ++c) o << (c ? "," : "") << cols[c];
  o << "\n";
  auto num = [](double v) { return number_text(v); };  // shortest round-trip
  auto field = [](const std::string& x) {  // RFC 4180 quoting for odd stage names
    if (x.find_first_of(",\"\n") == std::string::npos) return x;
    std::string q = "\"";
    for (char ch : x) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
  };
  for (std::size_t r = 0; r < size(); ++r) {
    o << num(t[r]) << ',' << field(stage_names[stage[r]]) << ',' << num(ke[r]) << ',' << num(vx_mean[r]) << ','
      << num(theta[r]) << ',' << int(measuring[r]) << ',' << num(ke_rot[r]) << ',' << num(z_com[r]) << ','
      << num(zc[r]) << ',' << num(chi[r]) << ',' << num(e_elastic[r]) << ',' << num(w_gravity[r]) << ','
      << num(e_dissipated[r]) << "\n";
  }
  return o.str();
}

}  // namespace chute
