#include "measure/profile_estimators.hpp"

#include <cmath>
#include <limits>

#include "measure/bagnold.hpp"
#include "measure/depth_average.hpp"
#include "measure/profile_channels.hpp"

namespace chute {

namespace {
const double kMissing = std::numeric_limits<double>::quiet_NaN();
double ratio(double a, double b) { return b > 0 ? a / b : kMissing; }
}  // namespace

const std::vector<ProfileField>& profile_fields() {
  using P = Profiles;
  static const std::vector<ProfileField> f = {
      {"z", "d", "bin centre height above the base surface", &P::z},
      {"phi", "1", "volume fraction (exact sphere-slab volumes, base grains included)", &P::phi},
      {"phi_flow", "1", "volume fraction of the flowing grains only", &P::phi_flow},
      {"vx", "sqrt(g d)", "mass-weighted mean velocity, x (downslope)", &P::vx},
      {"vy", "sqrt(g d)", "mass-weighted mean velocity, y", &P::vy},
      {"vz", "sqrt(g d)", "mass-weighted mean velocity, z", &P::vz},
      {"T", "g d", "granular temperature, paper Eq. (1)", &P::T},
      {"Zc", "1", "contacts per flowing grain (base contacts included), at grain centres", &P::Zc},
      {"chi", "1", "fraction of sliding contacts, at contact points", &P::chi},
      {"n_grains", "1", "flowing grains per bin per sample", &P::n_grains},
      {"n_contacts", "1", "contacts per bin per sample", &P::n_contacts},
      {"diss_sliding", "m g^(3/2) d^(-5/2)", "dissipation rate per unit volume, Coulomb sliding", &P::diss_sliding},
      {"diss_normal", "m g^(3/2) d^(-5/2)", "dissipation rate per unit volume, normal damping", &P::diss_normal},
      {"diss_tangential", "m g^(3/2) d^(-5/2)", "dissipation rate per unit volume, tangential damping", &P::diss_tangential},
      {"s_xx", "m g / d^2", "normal stress xx (compression positive), contact + kinetic", &P::s_xx},
      {"s_yy", "m g / d^2", "normal stress yy (compression positive)", &P::s_yy},
      {"s_zz", "m g / d^2", "normal stress zz (compression positive)", &P::s_zz},
      {"tau_xz", "m g / d^2", "shear stress sigma_zx (downslope traction on a plane z = const)", &P::tau_xz},
      {"p", "m g / d^2", "pressure on planes parallel to the base, p = s_zz", &P::p},
      {"p_mean", "m g / d^2", "mean normal stress (s_xx + s_yy + s_zz) / 3", &P::p_mean},
      {"p_kinetic", "m g / d^2", "kinetic (streaming) part of s_zz", &P::p_kinetic},
      {"mu_eff", "1", "effective friction tau_xz / p", &P::mu_eff},
      {"gamma_dot", "sqrt(g/d)", "shear rate dV_x/dz (local linear fit over +-smooth/2)", &P::gamma_dot},
      {"I", "1", "inertial number gamma_dot d / sqrt(p / rho)", &P::I},
      {"mobilization", "1", "mean |F_t| / (mu |F_n|) of the bin's contacts", &P::mobilization},
  };
  return f;
}

const std::vector<ScalarField>& scalar_fields() {
  using D = Derived;
  static const std::vector<ScalarField> f = {
      {"phi", "1", "depth average of phi over [0, H_measured]", &D::phi},
      {"vx", "sqrt(g d)", "depth average of V_x over [0, H_measured]", &D::vx},
      {"T", "g d", "depth average of T over [0, H_measured]", &D::T},
      {"Zc", "1", "depth average of Z_c over [0, H_measured]", &D::Zc},
      {"chi", "1", "depth average of chi over [0, H_measured]", &D::chi},
      {"zeta", "1", "<chi> <Z_c>", &D::zeta},
      {"phi_bulk", "1", "mean phi in the bulk region", &D::phi_bulk},
      {"z_bulk_lo", "d", "bulk region: lower bound (volume quantile bulk_lo)", &D::z_bulk_lo},
      {"z_bulk_hi", "d", "bulk region: upper bound (volume quantile bulk_hi)", &D::z_bulk_hi},
      {"H_measured", "d", "height where smoothed phi falls below surface_fraction * phi_bulk", &D::H_measured},
      {"bagnold_A", "1", "A of Eq. (2)", &D::bagnold_A},
      {"bagnold_r2", "1", "r^2 of the Eq. (2) fit", &D::bagnold_r2},
      {"bagnold_H", "d", "H used in the Eq. (2) fit", &D::bagnold_H},
      {"T_max_z", "d", "height of the maximum of T near the base", &D::T_max_z},
      {"T_max", "g d", "that maximum (smoothed T)", &D::T_max},
      {"diss_sliding", "m g^(3/2) d^(-3/2)", "sliding dissipation per unit base area", &D::diss_sliding},
      {"diss_normal", "m g^(3/2) d^(-3/2)", "normal-damping dissipation per unit base area", &D::diss_normal},
      {"diss_tangential", "m g^(3/2) d^(-3/2)", "tangential-damping dissipation per unit base area", &D::diss_tangential},
      {"gravity_power", "m g^(3/2) d^(-3/2)", "rho g sin(theta) * integral of phi_flow V_x dz", &D::gravity_power},
      {"gravity_power_direct", "m g^(3/2) d^(-3/2)", "sum of m g.v over flowing grains / base area", &D::gravity_power_direct},
      {"residual", "m g^(3/2) d^(-3/2)", "gravity_power - (sliding + normal + tangential)", &D::residual},
      {"residual_rel", "1", "residual / gravity_power", &D::residual_rel},
      {"mu_eff", "1", "sum of tau_xz / sum of p over the bulk bins", &D::mu_eff},
      {"I_bulk", "1", "mean inertial number over the bulk bins", &D::I_bulk},
      {"chi_I_exponent", "1", "b of chi ~ I^b, least squares in log-log over the bulk bins", &D::chi_I_exponent},
      {"chi_all", "1", "sliding fraction of all contacts of the layer", &D::chi_all},
  };
  return f;
}

ProfileResult estimate_profiles(const ProfileSums& s, const EstimatorContext& c) {
  ProfileResult r;
  const int nb = s.nbins;
  r.nbins = nb;
  Profiles& P = r.prof;
  for (const auto& f : profile_fields()) (P.*f.member).assign(nb, kMissing);
  P.hist.assign(static_cast<std::size_t>(nb) * c.n_hist, kMissing);
  const DepthBins& b = c.bins;
  const double n = double(s.samples);
  const double vol = n * c.area * b.width;  // bin volume × samples
  for (int k = 0; k < nb; ++k) {
    P.z[k] = b.centre(k);
    if (s.samples == 0) continue;
    auto B = [&](int ch) { return s.bin(k, ch); };
    P.phi[k] = B(chan::Vol) / vol;
    P.phi_flow[k] = B(chan::VolFlow) / vol;
    P.n_grains[k] = B(chan::Grains) / n;
    P.n_contacts[k] = B(chan::Contacts) / n;
    P.diss_sliding[k] = B(chan::PowSliding) / vol;
    P.diss_normal[k] = B(chan::PowNormal) / vol;
    P.diss_tangential[k] = B(chan::PowTangential) / vol;
    P.Zc[k] = ratio(B(chan::ContactEnds), B(chan::Grains));
    P.chi[k] = ratio(B(chan::Sliding), B(chan::Contacts));
    if (c.mu > 0) P.mobilization[k] = ratio(B(chan::Mobilized), B(chan::Contacts));
    for (int h = 0; h < c.n_hist; ++h)
      P.hist[static_cast<std::size_t>(k) * c.n_hist + h] = ratio(B(chan::Hist0 + h), B(chan::Contacts));
    // Velocity moments: K_ab = Σ m v_a v_b - (Σ m v_a)(Σ m v_b) / Σ m over all samples, so T is
    // Eq. (1) with ⟨⟩ the mass-weighted average over the bin's grains and the samples.
    const double M = B(chan::Mass);
    double Kxx = 0, Kyy = 0, Kzz = 0, Kxz = 0;
    if (M > 0) {
      const double mx = B(chan::Mvx), my = B(chan::Mvy), mz = B(chan::Mvz);
      P.vx[k] = mx / M;
      P.vy[k] = my / M;
      P.vz[k] = mz / M;
      Kxx = B(chan::Mvxx) - mx * mx / M;
      Kyy = B(chan::Mvyy) - my * my / M;
      Kzz = B(chan::Mvzz) - mz * mz / M;
      Kxz = B(chan::Mvxz) - mx * mz / M;
      P.T[k] = (Kxx + Kyy + Kzz) / (3.0 * M);
    }
    // Stress (compression positive): contact Σ r_a f_b plus kinetic Σ m δv_a δv_b, per volume.
    P.s_xx[k] = (B(chan::Sxx) + Kxx) / vol;
    P.s_yy[k] = (B(chan::Syy) + Kyy) / vol;
    P.s_zz[k] = (B(chan::Szz) + Kzz) / vol;
    P.tau_xz[k] = -(B(chan::Szx) + Kxz) / vol;
    P.p[k] = P.s_zz[k];
    P.p_mean[k] = (P.s_xx[k] + P.s_yy[k] + P.s_zz[k]) / 3.0;
    P.p_kinetic[k] = Kzz / vol;
    P.mu_eff[k] = P.p[k] > 0 ? P.tau_xz[k] / P.p[k] : kMissing;
  }
  P.gamma_dot = local_slope(P.z, P.vx, 0.5 * c.smooth);
  for (int k = 0; k < nb; ++k)
    P.I[k] = P.p[k] > 0 ? P.gamma_dot[k] * c.d / std::sqrt(P.p[k] / c.rho) : kMissing;

  // ---- derived numbers ----
  Derived& D = r.der;
  const int width = std::max(1, static_cast<int>(std::lround(c.smooth / b.width)) | 1);
  D.z_bulk_lo = volume_quantile(b, P.phi_flow, c.bulk_lo);
  D.z_bulk_hi = volume_quantile(b, P.phi_flow, c.bulk_hi);
  D.phi_bulk = interval_average(b, P.phi, D.z_bulk_lo, D.z_bulk_hi);
  D.H_measured = surface_height(b, moving_average(P.phi, width), c.surface_fraction * D.phi_bulk);
  const double H = D.H_measured;
  D.phi = interval_average(b, P.phi, 0.0, H);
  D.vx = interval_average(b, P.vx, 0.0, H);
  D.T = interval_average(b, P.T, 0.0, H);
  D.Zc = interval_average(b, P.Zc, 0.0, H);
  D.chi = interval_average(b, P.chi, 0.0, H);
  D.zeta = D.chi * D.Zc;

  D.bagnold_H = c.bagnold_nominal ? c.h_nominal : H;
  const BagnoldFit fit = bagnold_fit(P.z, P.vx, D.bagnold_H);
  D.bagnold_A = fit.A;
  D.bagnold_r2 = fit.r2;
  interval_maximum(b, moving_average(P.T, width), 0.0, c.tmax_search * H, &D.T_max_z, &D.T_max);

  // Depth integrals per unit base area (every bin, so nothing dissipated is left out).
  const double th = c.theta_deg * M_PI / 180.0;
  double gp = 0;
  D.diss_sliding = D.diss_normal = D.diss_tangential = 0;
  for (int k = 0; k < nb; ++k) {
    if (s.samples == 0) break;
    D.diss_sliding += P.diss_sliding[k] * b.width;
    D.diss_normal += P.diss_normal[k] * b.width;
    D.diss_tangential += P.diss_tangential[k] * b.width;
    if (std::isfinite(P.vx[k])) gp += P.phi_flow[k] * P.vx[k] * b.width;
  }
  if (s.samples == 0) D.diss_sliding = D.diss_normal = D.diss_tangential = kMissing;
  D.gravity_power = s.samples ? c.rho * std::sin(th) * gp : kMissing;
  D.gravity_power_direct = s.samples ? s.globals[glob::GravityPower] / (n * c.area) : kMissing;
  D.residual = D.gravity_power - (D.diss_sliding + D.diss_normal + D.diss_tangential);
  D.residual_rel = D.residual / D.gravity_power;
  D.chi_all = ratio(s.globals.empty() ? 0.0 : s.globals[glob::Sliding],
                    s.globals.empty() ? 0.0 : s.globals[glob::Contacts]);

  // Rheology over the bulk bins (centres inside the bulk region).
  double st = 0, sp = 0, si = 0, lx = 0, ly = 0, lxx = 0, lxy = 0;
  int ni = 0, nl = 0;
  for (int k = 0; k < nb; ++k) {
    if (!(P.z[k] >= D.z_bulk_lo && P.z[k] <= D.z_bulk_hi)) continue;
    if (std::isfinite(P.tau_xz[k]) && std::isfinite(P.p[k])) {
      st += P.tau_xz[k];
      sp += P.p[k];
    }
    if (std::isfinite(P.I[k])) {
      si += P.I[k];
      ++ni;
    }
    if (P.I[k] > 0 && P.chi[k] > 0) {
      const double x = std::log(P.I[k]), y = std::log(P.chi[k]);
      lx += x;
      ly += y;
      lxx += x * x;
      lxy += x * y;
      ++nl;
    }
  }
  D.mu_eff = sp > 0 ? st / sp : kMissing;
  D.I_bulk = ni ? si / ni : kMissing;
  const double den = nl * lxx - lx * lx;
  D.chi_I_exponent = (nl >= 3 && den > 0) ? (nl * lxy - lx * ly) / den : kMissing;
  return r;
}

std::vector<double> flatten(const ProfileResult& r) {
  std::vector<double> v;
  for (const auto& f : profile_fields()) v.insert(v.end(), (r.prof.*f.member).begin(), (r.prof.*f.member).end());
  v.insert(v.end(), r.prof.hist.begin(), r.prof.hist.end());
  for (const auto& f : scalar_fields()) v.push_back(r.der.*f.member);
  return v;
}

ProfileResult unflatten(const std::vector<double>& v, const ProfileResult& shape) {
  ProfileResult r = shape;
  std::size_t q = 0;
  auto take = [&](std::vector<double>& dst) {
    for (auto& x : dst) x = q < v.size() ? v[q++] : kMissing;
  };
  for (const auto& f : profile_fields()) take(r.prof.*f.member);
  take(r.prof.hist);
  for (const auto& f : scalar_fields()) r.der.*f.member = q < v.size() ? v[q++] : kMissing;
  return r;
}

}  // namespace chute
