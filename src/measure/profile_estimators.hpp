#pragma once
// From totalled raw sums to profiles and derived numbers: φ, V, T (paper Eq. 1), Z_c, χ,
// dissipation by mechanism, stresses, μ_eff, I, and the depth averages, ζ, flow height,
// Bagnold fit and temperature maximum. Every output is a plain function of the sums, so the
// block jackknife gives its error. Definitions: docs/measurements.md.
#include <string>
#include <vector>

#include "measure/block_accumulator.hpp"
#include "measure/depth_bins.hpp"

namespace chute {

struct EstimatorContext {
  DepthBins bins;
  double area = 1.0;      // base area lx ly, d²
  double rho = 1.0;       // grain material density (mean mass 1)
  double theta_deg = 0.0;
  double mu = 0.5;        // grain friction (mobilisation histogram)
  double d = 1.0;         // grain diameter in I = γ̇ d / sqrt(p/ρ)
  int n_hist = 10;
  double h_nominal = 0.0;
  // Derived-result options (scene keys profiles.*).
  double smooth = 1.0;            // d: width of the moving average used for H and T_max
  double bulk_lo = 0.2, bulk_hi = 0.8;  // bulk = between these quantiles of the flowing volume
  double surface_fraction = 0.5;  // H_measured: φ falls below this fraction of φ_bulk
  double tmax_search = 0.5;       // T maximum searched in [0, tmax_search · H_measured]
  bool bagnold_nominal = false;   // fit Eq. (2) with H_nominal instead of H_measured
};

struct Profiles {  // one value per bin
  std::vector<double> z, phi, phi_flow, vx, vy, vz, T, Zc, chi, n_grains, n_contacts;
  std::vector<double> diss_sliding, diss_normal, diss_tangential;
  std::vector<double> s_xx, s_yy, s_zz, tau_xz, p, p_mean, p_kinetic, mu_eff, gamma_dot, I;
  std::vector<double> mobilization;
  std::vector<double> hist;  // nbins × n_hist: fraction of the bin's contacts per class
};

struct Derived {
  double phi = 0, vx = 0, T = 0, Zc = 0, chi = 0, zeta = 0;  // depth averages over [0, H]
  double phi_bulk = 0, z_bulk_lo = 0, z_bulk_hi = 0, H_measured = 0;
  double bagnold_A = 0, bagnold_r2 = 0, bagnold_H = 0;
  double T_max_z = 0, T_max = 0;
  double diss_sliding = 0, diss_normal = 0, diss_tangential = 0;  // per unit base area
  double gravity_power = 0, gravity_power_direct = 0, residual = 0, residual_rel = 0;
  double mu_eff = 0, I_bulk = 0, chi_I_exponent = 0;
  double chi_all = 0;  // sliding fraction of every contact of the layer
};

struct ProfileResult {
  Profiles prof;
  Derived der;
  int nbins = 0;
};

ProfileResult estimate_profiles(const ProfileSums& s, const EstimatorContext& c);

// Names, units and meanings of every output (files, docs and flatten() follow this order).
struct ProfileField {
  const char* name;
  const char* unit;
  const char* doc;
  std::vector<double> Profiles::*member;
};
struct ScalarField {
  const char* name;
  const char* unit;
  const char* doc;
  double Derived::*member;
};
const std::vector<ProfileField>& profile_fields();
const std::vector<ScalarField>& scalar_fields();

std::vector<double> flatten(const ProfileResult& r);
// Inverse of flatten for a result of the same shape (used to carry jackknife errors).
ProfileResult unflatten(const std::vector<double>& v, const ProfileResult& shape);

}  // namespace chute
