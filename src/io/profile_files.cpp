#include "io/profile_files.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "io/h5file.hpp"
#include "model/number_text.hpp"
#include "measure/run_table.hpp"

namespace chute {

namespace {
const std::vector<std::string>& lead_columns() {
  static const std::vector<std::string> c = {"phi", "vx", "vy", "vz", "T", "Zc", "chi"};
  return c;
}
const ProfileField& field(const std::string& name) {
  for (const auto& f : profile_fields())
    if (name == f.name) return f;
  throw std::logic_error("no profile field " + name);
}
bool is_lead(const std::string& n) {
  for (const auto& c : lead_columns())
    if (c == n) return true;
  return n == "z";
}
}  // namespace

std::string profiles_csv(const ProfileReport& r, const DepthBins& bins) {
  std::vector<const ProfileField*> cols{&field("z")};
  for (const auto& c : lead_columns()) cols.push_back(&field(c));
  std::vector<const ProfileField*> errs;
  for (const auto& c : lead_columns()) errs.push_back(&field(c));
  std::vector<const ProfileField*> rest;
  for (const auto& f : profile_fields())
    if (!is_lead(f.name)) rest.push_back(&f);

  std::ostringstream o;
  bool first = true;
  auto head = [&](const std::string& n) {
    o << (first ? "" : ",") << n;
    first = false;
  };
  for (auto* f : cols) head(f->name);
  for (auto* f : errs) head(std::string(f->name) + "_err");
  for (auto* f : rest) {
    head(f->name);
    head(std::string(f->name) + "_err");
  }
  o << "\n";
  if (!r.has_data) return o.str();
  const Profiles &v = r.value.prof, &e = r.error.prof;
  const int k0 = bins.first_above_base();
  int top = k0 - 1;
  for (int k = k0; k < r.value.nbins; ++k)
    if (v.phi[k] > 0) top = k;
  auto put = [&](double x, bool comma) { o << (comma ? "," : "") << number_text(x); };  // shortest round-trip
  for (int k = k0; k <= top; ++k) {
    bool c = false;
    for (auto* f : cols) { put((v.*(f->member))[k], c); c = true; }
    for (auto* f : errs) put((e.*(f->member))[k], true);
    for (auto* f : rest) {
      put((v.*(f->member))[k], true);
      put((e.*(f->member))[k], true);
    }
    o << "\n";
  }
  return o.str();
}

void write_profiles_h5(const std::string& path, const ProfileReport& r, const ProfileOptions& o,
                       const TimeSeries* series, double z_base) {
  const std::string tmp = path + ".tmp";
  try {
    H5File f = H5File::create(tmp);
    f.attr("/", "format", std::string("chutelab-profiles"));
    f.attr("/", "format_version", std::int64_t(kProfilesFormatVersion));
    f.attr("/", "bin_width", o.sampler.bins.width);
    f.attr("/", "z_lo", o.sampler.bins.z_lo);
    f.attr("/", "z_base", z_base);
    f.attr("/", "area", o.est.area);
    f.attr("/", "rho", o.est.rho);
    f.attr("/", "theta_deg", r.theta_deg);
    f.attr("/", "H_nominal", o.est.h_nominal);
    f.attr("/", "samples", std::int64_t(r.samples));
    f.attr("/", "blocks", std::int64_t(r.blocks));
    f.attr("/", "t_start", r.has_data ? r.t_start : NAN);
    f.attr("/", "t_end", r.has_data ? r.t_end : NAN);
    f.attr("/", "regime", std::string(to_string(r.verdict.regime)));
    f.attr("/", "regime_reason", r.verdict.reason);
    f.attr("/", "from_steady_onset", std::int64_t(r.from_steady_onset));
    f.attr("/", "units", std::string("lengths d, times sqrt(d/g), velocities sqrt(g d), masses m (mean grain mass)"));
    f.group("/profiles");
    f.group("/derived");
    if (r.has_data) {
      for (const auto& fl : profile_fields()) {
        const std::string p = std::string("/profiles/") + fl.name;
        f.write(p, r.value.prof.*fl.member);
        f.attr(p, "unit", std::string(fl.unit));
        f.attr(p, "description", std::string(fl.doc));
        if (std::string(fl.name) == "z") continue;
        f.write(p + "_err", r.error.prof.*fl.member);
        f.attr(p + "_err", "unit", std::string(fl.unit));
        f.attr(p + "_err", "description", std::string("block-jackknife standard error of ") + fl.name);
      }
      const std::size_t nh = static_cast<std::size_t>(o.sampler.n_hist);
      if (nh > 0) {
        f.write("/profiles/mobilization_hist", r.value.prof.hist, nh);
        f.attr("/profiles/mobilization_hist", "unit", std::string("1"));
        f.attr("/profiles/mobilization_hist", "description",
               std::string("per bin (rows), fraction of contacts with |F_t|/(mu|F_n|) in each class (columns); "
                           "the last class holds the sliding contacts"));
        f.write("/profiles/mobilization_hist_err", r.error.prof.hist, nh);
        std::vector<double> edges(nh + 1);
        for (std::size_t h = 0; h <= nh; ++h) edges[h] = double(h) / double(nh);
        f.write("/profiles/mobilization_hist_edges", edges);
      }
      for (const auto& sf : scalar_fields()) {
        const std::string p = std::string("/derived/") + sf.name;
        f.write(p, std::vector<double>{r.value.der.*sf.member});
        f.attr(p, "unit", std::string(sf.unit));
        f.attr(p, "description", std::string(sf.doc));
        f.attr(p, "error", r.error.der.*sf.member);
      }
      f.write("/derived/exact_dissipation_rates",
              std::vector<double>{r.exact_sliding, r.exact_normal, r.exact_tangential, r.exact_gravity});
      f.attr("/derived/exact_dissipation_rates", "unit", std::string("m g^(3/2) d^(-3/2)"));
      f.attr("/derived/exact_dissipation_rates", "description",
             std::string("sliding, normal, tangential dissipation and gravity work rate per unit base area "
                         "over the averaging window, from the engine's energy tallies"));
    }
    if (series) {
      const TimeSeries& s = *series;
      f.group("/timeseries");
      struct Col { const char* name; const std::vector<double>* v; const char* unit; };
      const Col cols[] = {{"t", &s.t, "sqrt(d/g)"},          {"theta", &s.theta, "deg"},
                          {"ke", &s.ke, "m g d per flowing grain"},
                          {"ke_rot", &s.ke_rot, "m g d per flowing grain"},
                          {"vx_mean", &s.vx_mean, "sqrt(g d)"}, {"z_com", &s.z_com, "d"},
                          {"zc", &s.zc, "1"},                  {"chi", &s.chi, "1"},
                          {"e_elastic", &s.e_elastic, "m g d per flowing grain"},
                          {"w_gravity", &s.w_gravity, "m g d per flowing grain (cumulative)"},
                          {"e_dissipated", &s.e_dissipated, "m g d per flowing grain (cumulative)"}};
      for (const auto& c : cols) {
        const std::string p = std::string("/timeseries/") + c.name;
        f.write(p, *c.v);
        f.attr(p, "unit", std::string(c.unit));
      }
      f.write("/timeseries/stage", s.stage);
      std::string names;
      for (std::size_t k = 0; k < s.stage_names.size(); ++k) names += (k ? "\n" : "") + s.stage_names[k];
      f.attr("/timeseries/stage", "names", names);
      f.attr("/timeseries/stage", "description", std::string("index into the newline-separated attribute 'names'"));
      f.write("/timeseries/measuring", s.measuring);
    }
    f.flush();
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::filesystem::rename(tmp, path);
}

RunProfiles read_run_profiles(const std::string& path) {
  if (!std::filesystem::exists(path)) throw RunTableError("no profiles file '" + path + "'");
  RunProfiles r;
  try {
    const H5File f = H5File::open_read(path);
    if (!f.exists("/profiles/z")) throw RunTableError("'" + path + "' holds no profiles (nothing was measured)");
    r.z = f.read_f64("/profiles/z");
    const std::size_t n = r.z.size();
    for (const auto& fl : profile_fields()) {
      const std::string name = fl.name;
      if (name == "z" || !f.exists("/profiles/" + name)) continue;
      r.value[name] = f.read_f64("/profiles/" + name, n);
      r.error[name] = f.exists("/profiles/" + name + "_err") ? f.read_f64("/profiles/" + name + "_err", n)
                                                            : std::vector<double>(n, NAN);
    }
    auto derived = [&](const char* k) { return f.exists(std::string("/derived/") + k) ? f.read_f64(std::string("/derived/") + k, 1)[0] : NAN; };
    r.z_bulk_lo = derived("z_bulk_lo");
    r.z_bulk_hi = derived("z_bulk_hi");
  } catch (const RunTableError&) {
    throw;
  } catch (const std::exception& e) {
    throw RunTableError("cannot read '" + path + "': " + e.what());
  }
  return r;
}

}  // namespace chute
