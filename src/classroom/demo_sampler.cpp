#include "classroom/demo_sampler.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "classroom/live_session.hpp"

namespace chute {

BlockStat block_stat(const std::vector<double>& v, int blocks) {
  BlockStat r;
  r.samples = v.size();
  r.err = NAN;  // unknown until there are enough samples for the blocks
  if (v.empty()) return r;
  double sum = 0;
  for (double x : v) sum += x;
  r.mean = sum / double(v.size());
  const std::size_t half = v.size() / 2;
  if (half > 0) {
    double a = 0, b = 0;
    for (std::size_t i = 0; i < half; ++i) a += v[i];
    for (std::size_t i = v.size() - half; i < v.size(); ++i) b += v[i];
    r.drift = r.mean != 0 ? (b - a) / double(half) / r.mean : 0.0;
  }
  // Equal blocks over the latest samples (the oldest remainder is left out).
  const std::size_t per = v.size() / std::size_t(std::max(1, blocks));
  if (blocks < 2 || per == 0) return r;
  const std::size_t first = v.size() - per * std::size_t(blocks);
  std::vector<double> m(std::size_t(blocks), 0.0);
  for (int k = 0; k < blocks; ++k) {
    for (std::size_t i = 0; i < per; ++i) m[std::size_t(k)] += v[first + std::size_t(k) * per + i];
    m[std::size_t(k)] /= double(per);
  }
  double mm = 0;
  for (double x : m) mm += x;
  mm /= blocks;
  double var = 0;
  for (double x : m) var += (x - mm) * (x - mm);
  var /= double(blocks - 1);
  r.err = std::sqrt(var / blocks);
  r.blocks = blocks;
  return r;
}

DemoSample sample_flow(const Snapshot& s, double bin_width) {
  const InstantAverages a = instant_averages(s);  // V_x, Z_c, chi and the whole-layer variance
  DemoSample d;
  d.t = s.time;
  d.measuring = s.measuring;
  d.vx = a.vx;
  d.T_layer = a.T;
  d.Zc = a.Zc;
  d.chi = a.chi;
  d.zeta = a.zeta;
  // Local temperature: velocity fluctuations about the mean of each depth bin, so that the
  // shear profile itself is not counted as agitation.
  struct Bin { double m = 0; Vec3 p = Vec3::Zero(), p2 = Vec3::Zero(); };
  std::vector<Bin> bins;
  const Grains& g = s.grains;
  double m_all = 0, ke = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.fixed[i]) continue;
    const double z = g.x[i].z() - s.z_base;
    const auto k = std::size_t(std::max(0.0, std::floor(z / bin_width)));
    if (k > 100000) continue;  // a grain thrown absurdly high: not part of the layer
    if (k >= bins.size()) bins.resize(k + 1);
    Bin& b = bins[k];
    b.m += g.m[i];
    b.p += g.m[i] * g.v[i];
    b.p2 += g.m[i] * g.v[i].cwiseProduct(g.v[i]);
    m_all += g.m[i];
    ke += 0.5 * g.m[i] * g.v[i].squaredNorm();
    ++n;
  }
  double t_sum = 0;
  for (const Bin& b : bins) {
    if (b.m <= 0) continue;
    const Vec3 mean = b.p / b.m;
    t_sum += b.m * ((b.p2 / b.m) - mean.cwiseProduct(mean)).sum() / 3.0;
  }
  d.T = m_all > 0 ? t_sum / m_all : 0.0;
  d.ke = n ? ke / double(n) : 0.0;
  return d;
}

void DemoSampler::observe(const Snapshot& s) {
  if (!s.contacts) return;  // Z_c and chi need a record step
  series_.push_back(sample_flow(s, opt_.bin_width));
  if (!opt_.live_csv.empty()) {
    // A long run can be watched while it relaxes (the final series.csv replaces this file).
    std::ofstream f(opt_.live_csv, std::ios::app);
    if (series_.size() == 1) f << "t,measuring,vx,T,T_layer,Zc,chi,zeta,ke\n";
    const DemoSample& d = series_.back();
    f << d.t << ',' << int(d.measuring) << ',' << d.vx << ',' << d.T << ',' << d.T_layer << ',' << d.Zc << ','
      << d.chi << ',' << d.zeta << ',' << d.ke << '\n';
  }
  if (s.measuring) {
    if (!have_first_) e_first_ = s.energy;
    have_first_ = true;
    e_last_ = s.energy;
  }
}

BlockStat DemoSampler::stat(double DemoSample::*field) const {
  std::vector<double> v;
  for (const auto& d : series_)
    if (d.measuring) v.push_back(d.*field);
  return block_stat(v, opt_.blocks);
}

std::string DemoSampler::series_csv() const {
  std::ostringstream o;
  o.precision(8);
  o << "t,measuring,vx,T,T_layer,Zc,chi,zeta,ke\n";
  for (const auto& d : series_)
    o << d.t << ',' << int(d.measuring) << ',' << d.vx << ',' << d.T << ',' << d.T_layer << ',' << d.Zc << ','
      << d.chi << ',' << d.zeta << ',' << d.ke << '\n';
  return o.str();
}

void DemoSampler::finish(const Snapshot& s, nlohmann::json& sum) {
  const std::pair<const char*, double DemoSample::*> fields[] = {
      {"vx", &DemoSample::vx},   {"T", &DemoSample::T},     {"T_layer", &DemoSample::T_layer},
      {"Zc", &DemoSample::Zc},   {"chi", &DemoSample::chi}, {"zeta", &DemoSample::zeta},
      {"ke", &DemoSample::ke}};
  nlohmann::json avg, err, drift;
  std::size_t samples = 0;
  double t0 = NAN, t1 = NAN;
  for (const auto& d : series_)
    if (d.measuring) {
      if (std::isnan(t0)) t0 = d.t;
      t1 = d.t;
    }
  for (const auto& [name, f] : fields) {
    const BlockStat b = stat(f);
    avg[name] = b.mean;
    err[name] = b.err;
    drift[name] = b.drift;
    samples = b.samples;
  }
  nlohmann::json& out = sum["demo_sampler"];
  out["averages"] = avg;
  out["averages_err"] = err;
  out["averages_drift"] = drift;
  out["definition"] = "whole flowing layer, mass-weighted; T about each depth bin's mean (src/classroom/demo_sampler.cpp)";
  out["averaging_window"] = {{"t_start", std::isnan(t0) ? nlohmann::json(nullptr) : nlohmann::json(t0)},
                             {"t_end", std::isnan(t1) ? nlohmann::json(nullptr) : nlohmann::json(t1)},
                             {"samples", samples},
                             {"blocks", opt_.blocks}};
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
}

}  // namespace chute
