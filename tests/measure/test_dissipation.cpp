// Dissipation by mechanism: a single grain sliding against its supports dissipates exactly the
// friction work computed analytically; in a real steady flow the measured dissipation
// balances the gravity power.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/engine.hpp"
#include "io/h5file.hpp"
#include "measure/profile_observer.hpp"
#include "measure_runs.hpp"

namespace chute {
namespace {

// A unit grain (d = 1, m = 1) resting in a pocket of four fixed grains (d = 1) whose centres
// lie a = 0.6 from its axis, spinning about the vertical at ω0. Each contact normal makes an
// angle α with the vertical (sin α = a / (1 - δ)); the four normal forces carry the weight,
// F_n = m g / (4 cos α). The contact points slide azimuthally at r ω sin α, so friction
// μ F_n acts at all four: total power P = 4 μ F_n r ω sin α = μ m g r ω tan α and
// I dω/dt = -μ m g r tan α (I = 2/5 m r²). The centre does not move (the forces form a couple).
struct SpinningGrain {
  Grains g;
  Box box{10.0, 10.0};
  ModelParams p;
  double a = 0.6, r = 0.5, w0 = 10.0, tan_alpha = 0.0, delta = 0.0;
  double rho = 6.0 / M_PI;

  SpinningGrain() {
    p.k_n = 1e5;
    p.k_t = 2.0 / 7.0 * p.k_n;
    p.mu = 0.5;
    p.dt = 1e-4;
    for (auto [dx, dy] : {std::pair{a, 0.0}, {-a, 0.0}, {0.0, a}, {0.0, -a}})
      g.add(Vec3(5 + dx, 5 + dy, 0.0), 0.5, rho, true);
    // Equilibrium overlap: k_n δ cos α = m g / 4 with cos α from δ (fixed point).
    for (int it = 0; it < 50; ++it) {
      const double cos_a = std::sqrt(1 - a * a / ((1 - delta) * (1 - delta)));
      delta = 1.0 / (4 * p.k_n * cos_a);
    }
    const double h = std::sqrt((1 - delta) * (1 - delta) - a * a);
    tan_alpha = a / h;
    const auto top = g.add(Vec3(5, 5, h), r, rho, false);
    g.w[top] = Vec3(0, 0, w0);
  }
  double inertia() const { return 0.4 * 1.0 * r * r; }
  double decel() const { return p.mu * 1.0 * r * tan_alpha / inertia(); }  // |dω/dt|
};

TEST(Dissipation, SpinningGrainDissipatesTheAnalyticFrictionWork) {
  SpinningGrain s;
  ASSERT_NEAR(s.g.m.back(), 1.0, 1e-12);
  ASSERT_NEAR(1.0 / s.g.inv_I.back(), s.inertia(), 1e-12);
  EngineOptions eo;
  Engine e(s.g, s.box, s.p, eo);
  const double T = 1.0;  // well before it stops at ω0 / decel ≈ 4.4
  const auto steps = std::llround(T / s.p.dt);
  e.advance(steps - 1);
  e.advance_recording();
  // Friction work over [0, T]: ∫ μ m g r tan α ω(t) dt with ω = ω0 - decel t.
  const double work = s.p.mu * s.r * s.tan_alpha * (s.w0 * T - 0.5 * s.decel() * T * T);
  EXPECT_NEAR(e.energy().diss_sliding, work, 2e-4 * work);
  EXPECT_EQ(e.energy().diss_normal + 1.0, 1.0 + e.energy().diss_normal);  // finite
  EXPECT_LT(e.energy().diss_normal, 1e-6 * work);  // nothing moves normally
  // The spin decays linearly as predicted, the centre stays put.
  const auto i = std::find(e.grains().fixed.begin(), e.grains().fixed.end(), 0) - e.grains().fixed.begin();
  EXPECT_NEAR(e.grains().w[i].z(), s.w0 - s.decel() * T, 1e-4 * s.w0);
  EXPECT_LT(e.grains().v[i].norm(), 1e-9);
  // Each contact reports the instantaneous power μ F_n r ω sin α, and is sliding.
  const EngineView snap = e.view();
  ASSERT_EQ(snap.contacts->size(), 4u);
  const double w = e.grains().w[i].z();
  const double cos_a = 1.0 / std::sqrt(1 + s.tan_alpha * s.tan_alpha);
  const double per_contact = s.p.mu * (1.0 / (4 * cos_a)) * s.r * w * s.tan_alpha * cos_a;
  double recorded = 0;
  for (const auto& c : *snap.contacts) {
    recorded += c.power_sliding;
    EXPECT_TRUE(c.sliding);
    EXPECT_NEAR(c.power_sliding, per_contact, 1e-4 * per_contact);
    EXPECT_NEAR(c.ft.norm(), s.p.mu * std::fabs(c.fn), 1e-9);
  }
  // The profile estimator's depth integral per unit area, times the area, is that total.
  ProfileOptions o;
  o.sampler.bins = DepthBins::make(0.25, 1.0);
  o.est.area = s.box.lx * s.box.ly;
  o.est.bins = o.sampler.bins;
  ProfileObserver obs(o, nullptr);
  obs.observe(Snapshot{snap, 0.0, 0.0, "spin", true});  // a level chute, measuring
  const ProfileReport rep = obs.report();
  EXPECT_NEAR(rep.value.der.diss_sliding * o.est.area, recorded, 1e-12 * recorded);
  EXPECT_NEAR(rep.value.der.diss_normal, 0.0, 1e-15);
}

TEST(Dissipation, SpinningGrainEnergyIsAccountedFor) {
  // Rotational energy lost = dissipated + spring energy left, to the integrator's accuracy.
  SpinningGrain s;
  Engine e(s.g, s.box, s.p, EngineOptions{});
  const double e0 = rotational_energy(e.grains());
  e.advance(19999);
  e.advance_recording();
  const double lost = e0 - rotational_energy(e.grains()) - kinetic_energy(e.grains());
  const double diss = e.energy().diss_sliding + e.energy().diss_normal;
  EXPECT_NEAR(lost, diss + (e.elastic_energy() - 4 * 0.5 * s.p.k_n * s.delta * s.delta), 1e-4 * lost);
}

TEST(DissipationRuns, SteadyFlowEnergyBalanceCloses) {
  const std::string run = testing::steady_flow_run();
  ASSERT_FALSE(run.empty());
  const auto s = testing::read_json(run + "/summary.json");
  ASSERT_EQ(s["regime"], "steady");
  const auto& d = s["dissipation"];
  const double gp = d["gravity_power"].get<double>();
  const double sum = d["sliding"].get<double>() + d["normal"].get<double>() + d["tangential"].get<double>();
  EXPECT_GT(gp, 1.0);
  EXPECT_DOUBLE_EQ(d["tangential"].get<double>(), 0.0);  // γ_t = 0
  // Sampled profiles (power at the sampled steps, placed at the contact points): the residual
  // is zero within 3 standard errors, and within 5 % of the gravity power.
  EXPECT_NEAR(d["residual"].get<double>(), gp - sum, 1e-9);
  EXPECT_LT(std::fabs(d["residual"].get<double>()), 3 * d["errors"]["residual"].get<double>());
  EXPECT_LT(std::fabs(d["residual_rel"].get<double>()), 0.05);
  // The engine's exact tallies over the same window (from the time series, per flowing
  // grain): gravity work = dissipation + change of kinetic, rotational and elastic energy to
  // 1 %; and the flow is steady enough that the dissipation rate is the gravity power to 5 %.
  const auto& x = d["exact"];
  const double exact = x["sliding"].get<double>() + x["normal"].get<double>() + x["tangential"].get<double>();
  EXPECT_NEAR(exact / x["gravity_work_rate"].get<double>(), 1.0, 0.05);
  const auto ts = testing::read_csv_columns(run + "/timeseries.csv",
                                            {"t", "ke", "ke_rot", "e_elastic", "w_gravity", "e_dissipated"});
  const double t0 = s["averaging_window"]["t_start"].get<double>(), t1 = s["averaging_window"]["t_end"].get<double>();
  std::size_t a = 0, b = 0;
  for (std::size_t r = 0; r < ts[0].size(); ++r) {
    if (std::fabs(ts[0][r] - t0) < std::fabs(ts[0][a] - t0)) a = r;
    if (std::fabs(ts[0][r] - t1) < std::fabs(ts[0][b] - t1)) b = r;
  }
  ASSERT_GT(ts[0][b] - ts[0][a], 10.0);
  const double dW = ts[4][b] - ts[4][a], dD = ts[5][b] - ts[5][a];
  const double dE = (ts[1][b] + ts[2][b] + ts[3][b]) - (ts[1][a] + ts[2][a] + ts[3][a]);
  EXPECT_NEAR(dW - dD - dE, 0.0, 0.01 * dW);
  // The sampled sliding dissipation estimates the exact one within 3 of its errors.
  EXPECT_NEAR(d["sliding"].get<double>(), x["sliding"].get<double>(), 3 * d["errors"]["sliding"].get<double>());
  // Gravity power from the profiles (ρ g sin θ ∫ φ V_x dz) and summed grain by grain agree.
  EXPECT_NEAR(gp / d["gravity_power_direct"].get<double>(), 1.0, 0.02);
  // The depth profiles in profiles.h5 (every bin, the base region included) integrate to the
  // totals; the CSV starts at z = 0 and misses what contacts inside the base dissipate.
  H5File f = H5File::open_read(run + "/profiles.h5");
  const double w = f.attr_f64("/", "bin_width");
  for (const char* m : {"sliding", "normal"}) {
    double total = 0;
    for (double v : f.read_f64(std::string("/profiles/diss_") + m)) total += v * w;
    EXPECT_NEAR(total, d[m].get<double>(), 1e-9 * d[m].get<double>()) << m;
  }
  EXPECT_EQ(f.attr_str("/", "regime"), "steady");
  EXPECT_EQ(f.read_f64("/timeseries/t").size(), f.read_i32("/timeseries/stage").size());
}

}  // namespace
}  // namespace chute
