// Stress profiles on real runs: a static pile carries its weight (hydrostatic pressure) with
// τ/p = tan θ; a steady flow has μ_eff = tan θ (the chute's momentum balance).
#include <gtest/gtest.h>

#include <cmath>

#include "measure_runs.hpp"

namespace chute {
namespace {

TEST(StressRuns, StaticPilePressureIsHydrostatic) {
  const std::string run = testing::static_pile_run();
  ASSERT_FALSE(run.empty());
  const auto s = testing::read_json(run + "/summary.json");
  ASSERT_EQ(s["regime"], "arrested");
  const auto c = testing::read_csv_columns(run + "/profiles.csv", {"z", "p", "phi_flow", "p_err"});
  const auto &z = c[0], &p = c[1], &phi = c[2];
  const double w = z[1] - z[0], th = 15.0 * M_PI / 180.0, rho = testing::tiny_rho();
  const std::size_t n = z.size();
  // ρ g cos θ ∫_z^∞ φ_flow dz' at each bin centre.
  std::vector<double> hydro(n);
  for (std::size_t k = 0; k < n; ++k) {
    double above = 0.5 * phi[k] * w;
    for (std::size_t q = k + 1; q < n; ++q) above += phi[q] * w;
    hydro[k] = rho * std::cos(th) * above;
  }
  const double H = s["H_measured"].get<double>();
  ASSERT_GT(H, 3.0);
  // Averaged over 1 d (the centre-based weight and the volume-based one differ inside a
  // layer), inside the pile: within 2 %. Measured: 0.3-1 %.
  int windows = 0;
  for (std::size_t k = 0; k + 4 <= n; k += 2) {
    const double top = z[k + 3] + w / 2;
    if (z[k] - w / 2 < 0.5 || top > H - 0.5) continue;
    double a = 0, b = 0;
    for (std::size_t q = k; q < k + 4; ++q) {
      a += p[q] / 4;
      b += hydro[q] / 4;
    }
    EXPECT_NEAR(a / b, 1.0, 0.02) << "window from z = " << z[k] - w / 2;
    ++windows;
  }
  EXPECT_GE(windows, 4);
}

TEST(StressRuns, StaticPileFrictionIsTanTheta) {
  const std::string run = testing::static_pile_run();
  ASSERT_FALSE(run.empty());
  const auto r = testing::read_json(run + "/summary.json")["rheology"];
  const double mu = r["mu_eff"].get<double>(), err = r["mu_eff_err"].get<double>();
  EXPECT_LT(err, 0.01);
  EXPECT_NEAR(mu, std::tan(15.0 * M_PI / 180.0), 3 * err + 1e-3);
  EXPECT_NEAR(r["tan_theta"].get<double>(), std::tan(15.0 * M_PI / 180.0), 1e-12);
}

TEST(StressRuns, SteadyFlowFrictionIsTanTheta) {
  const std::string run = testing::steady_flow_run();
  ASSERT_FALSE(run.empty());
  const auto s = testing::read_json(run + "/summary.json");
  ASSERT_EQ(s["regime"], "steady") << s["regime_detail"].dump();
  EXPECT_EQ(s["stages"][1]["ended_by"], "steady");  // the "steady" judge ended the relaxation
  const double mu = s["rheology"]["mu_eff"].get<double>(), err = s["rheology"]["mu_eff_err"].get<double>();
  EXPECT_LT(err, 0.03);
  EXPECT_NEAR(mu, std::tan(28.0 * M_PI / 180.0), 3 * err);
  // A dense inertial flow: I of order 0.1-1, χ between 0 and 1.
  EXPECT_GT(s["rheology"]["I_bulk"].get<double>(), 0.05);
  EXPECT_LT(s["rheology"]["I_bulk"].get<double>(), 1.5);
  // The profile's μ_eff(z) in the bulk agrees with tan θ too, bin by bin within 4 errors.
  const auto c = testing::read_csv_columns(run + "/profiles.csv", {"z", "mu_eff", "mu_eff_err"});
  const double lo = s["rheology"]["bulk"][0].get<double>(), hi = s["rheology"]["bulk"][1].get<double>();
  int bins = 0;
  for (std::size_t k = 0; k < c[0].size(); ++k) {
    if (c[0][k] < lo || c[0][k] > hi) continue;
    EXPECT_NEAR(c[1][k], std::tan(28.0 * M_PI / 180.0), 4 * c[2][k] + 0.02) << "z = " << c[0][k];
    ++bins;
  }
  EXPECT_GE(bins, 8);
}

}  // namespace
}  // namespace chute
