// The engine at the edges of its parameter space: friction from 0 to 10, very stiff and very
// soft grains, thin and thick flows, below and far above the flow threshold, a grain fired
// into the pile. Each asserts numbers, not just "it ran".
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "chute/incline.hpp"
#include "run/configure.hpp"
#include "run/run.hpp"
#include "measure/health.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace chute;

namespace {
const char* kSmall = R"(seed = 5
[box]
lx = 6.0
ly = 6.0
h = 4.0
[contact]
k_n = 5.6e4
[base]
pack_height = 5.0
)";

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("chutelab-extremes-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs a scene through the whole pipeline in-process; returns the exit code and the summary.
int run_small(const std::string& name, const std::vector<std::string>& sets, nlohmann::json* sum,
              const std::string& text = kSmall) {
  const fs::path d = scratch(name);
  std::ofstream(d / "scene.toml") << text;
  RunArgs a;
  a.scene = (d / "scene.toml").string();
  a.sets = sets;
  a.sets.push_back("base.cache_dir=" + (d.parent_path() / "cache").string());
  a.out = (d / "run").string();
  a.threads = 1;  // tiny systems: threads only add barriers
  a.quiet = true;
  const int rc = run_scene(a);
  std::ifstream f(d / "run" / "summary.json");
  if (f && sum) *sum = nlohmann::json::parse(f);
  return rc;
}

// A settled small pile, as an engine ready to be tilted (and its base height).
std::unique_ptr<Engine> small_engine(const std::vector<std::string>& sets, double* z_base = nullptr) {
  Scene s = Scene::from_string(kSmall, [&] {
    auto v = sets;
    v.push_back("base.cache_dir=" + (fs::temp_directory_path() / ("chutelab-extremes-" + std::to_string(::getpid())) / "cache").string());
    return v;
  }());
  const ChuteConfig c = chute_config(s);
  InitialState init = prepare_initial_state(s, c, 1, [](const std::string&) {});
  if (z_base) *z_base = init.z_base;
  return std::make_unique<Engine>(std::move(init.grains), c.box, c.model, tu::options(1));
}
}  // namespace

class FrictionRange : public ::testing::Test {
 protected:
  // Sliding fraction, and checks of the Coulomb law on every contact, after flowing at 30°.
  static double sliding_fraction(double mu) {
    auto e = small_engine({"contact.mu=" + std::to_string(mu)});
    tilt(*e, 26.0);
    e->advance(static_cast<std::int64_t>(3.0 / e->model().dt));
    double sliding = 0, n = 0;
    for (int k = 0; k < 40; ++k) {
      e->advance(100);
      e->advance_recording();
      for (const auto& c : e->records()) {
        if (c.i < 0) continue;
        EXPECT_TRUE(std::isfinite(c.fn) && std::isfinite(c.ft.norm()));
        const double limit = mu * std::fabs(c.fn);
        EXPECT_LE(c.ft.norm(), limit * (1 + 1e-12) + 1e-300) << "Coulomb violated at mu = " << mu;
        if (c.sliding) {
          EXPECT_NEAR(c.ft.norm(), limit, 1e-12 * limit);
        }
        sliding += c.sliding;
        n += 1;
      }
    }
    EXPECT_GT(n, 400);
    if (mu == 0.0) {
      EXPECT_EQ(e->pairs().history_size, 0);  // no tangential history at all
    }
    return sliding / n;
  }
};

TEST_F(FrictionRange, CoulombHoldsAndChiFallsAsMuGrows) {
  const double chi0 = sliding_fraction(0.0), chi05 = sliding_fraction(0.5), chi1 = sliding_fraction(1.0),
               chi10 = sliding_fraction(10.0);
  std::printf("chi(mu): 0 -> %.4f, 0.5 -> %.4f, 1 -> %.4f, 10 -> %.4f\n", chi0, chi05, chi1, chi10);
  EXPECT_EQ(chi0, 0.0);
  EXPECT_GT(chi05, 0.1);
  EXPECT_LT(chi1, chi05);
  EXPECT_LT(chi10, 0.05);  // sliding survives only where F_n vanishes (contact onset and end)
  EXPECT_LT(chi10, 0.2 * chi1);
  EXPECT_LT(chi10, chi1);
}

TEST(Extremes, EnergyBalanceConvergesWithTheTimeStep) {
  // The sliding tally counts the spring work as velocity Verlet does (trapezoidal forces over
  // the step, see model/tangential.hpp), so the balance no longer carries the first-order
  // bias it had (-5 % at n_c = 50 when the trial spring energy removed was counted): what is
  // left at either step is the integrator's own error, well below 0.5 %.
  nlohmann::json a, b;
  const std::vector<std::string> common = {"flow.theta_deg=28", "protocol.erase_duration=0", "protocol.relax_duration=3",
                                           "protocol.measure_duration=0", "health.interval=0.25"};
  auto sa = common, sb = common;
  sa.push_back("time.n_c=50");
  sb.push_back("time.n_c=100");
  ASSERT_EQ(run_small("balance50", sa, &a), 0);
  ASSERT_EQ(run_small("balance100", sb, &b), 0);
  const double ra = std::fabs(a["health"]["energy_residual"].get<double>());
  const double rb = std::fabs(b["health"]["energy_residual"].get<double>());
  EXPECT_LT(ra, 0.005);
  EXPECT_LT(rb, 0.005);
}

TEST(Extremes, DensePackHoldsAtEveryRestitution) {
  // Binary collisions hit e_n in test_binary_collision.cpp; here a dense pile flows at each
  // target without blowing up: health checks pass, the energy balance closes, overlaps stay small.
  for (double e : {0.1, 0.5, 0.99}) {
    nlohmann::json s;
    ASSERT_EQ(run_small("en" + std::to_string(int(100 * e)),
                        {"contact.e_n=" + std::to_string(e), "flow.theta_deg=24", "protocol.erase_duration=0",
                         "protocol.relax_duration=2", "protocol.measure_duration=0", "health.interval=0.25"},
                        &s),
              0)
        << "e_n = " << e;
    // Strong damping is integrated less exactly: at e_n = 0.1 the residual is 1.1 %, 0.41 %, 0.08 %
    // at n_c = 50, 100, 200 (it converges with dt; 1e-4 at e_n = 0.5 and 0.99).
    std::printf("e_n = %.2f: energy residual %.2e, overlap max %.3g d\n", e,
                s["health"]["energy_residual"].get<double>(), s["health"]["overlap_max"].get<double>());
    EXPECT_LT(std::fabs(s["health"]["energy_residual"].get<double>()), 0.02) << "e_n = " << e;
    EXPECT_LT(s["health"]["overlap_max"].get<double>(), 0.05) << "e_n = " << e;
    const double ke = s["final_kinetic_energy"].get<double>() / s["N_flowing"].get<double>();
    EXPECT_TRUE(std::isfinite(ke)) << "e_n = " << e;
    EXPECT_LT(ke, 10.0) << "e_n = " << e;  // 2 time units of free fall from rest would give ~2 per grain
  }
}

TEST(Extremes, VeryStiffGrainsBalanceEnergy) {
  nlohmann::json s;
  ASSERT_EQ(run_small("stiff", {"contact.k_n=5.6e7", "box.h=2", "flow.theta_deg=28", "protocol.erase_duration=0",
                                "protocol.relax_duration=0.25", "protocol.measure_duration=0", "time.n_c=100",
                                "health.interval=0.025"},
                      &s),
            0);
  EXPECT_LT(std::fabs(s["health"]["energy_residual"].get<double>()), 0.03);
  EXPECT_LT(s["health"]["overlap_max"].get<double>(), 1e-3);  // stiff: tiny overlaps
}

TEST(Extremes, VerySoftGrainsReportAndFlagOverlaps) {
  nlohmann::json s;
  const std::vector<std::string> soft = {"contact.k_n=5.6e3", "flow.theta_deg=26", "protocol.erase_duration=1",
                                         "protocol.relax_duration=2", "protocol.measure_duration=0", "time.n_c=100"};
  ASSERT_EQ(run_small("soft", soft, &s), 0);
  const double mean = s["health"]["overlap_mean"].get<double>(), mx = s["health"]["overlap_max"].get<double>();
  EXPECT_GT(mean, 1e-4);
  EXPECT_GT(mx, mean);
  EXPECT_LT(std::fabs(s["health"]["energy_residual"].get<double>()), 0.03);
  // Below the reported maximum overlap, the run is stopped with a message naming the overlap.
  auto strict = soft;
  strict.push_back("health.max_overlap=" + std::to_string(0.5 * mx));
  nlohmann::json f;
  EXPECT_EQ(run_small("soft-flagged", strict, &f), 4);
  EXPECT_NE(f["error"].get<std::string>().find("overlap"), std::string::npos);
  EXPECT_TRUE(fs::exists(scratch("x").parent_path() / "soft-flagged" / "run" / "failed_state.h5"));
}

TEST(Extremes, ThinAndThickFlows) {
  for (double h : {5.0, 50.0}) {
    nlohmann::json s;
    ASSERT_EQ(run_small("h" + std::to_string(int(h)), {"box.h=" + std::to_string(h), "protocol.erase_duration=0.5",
                                                        "protocol.relax_duration=0.5", "protocol.measure_duration=0"},
                        &s),
              0);
    SCOPED_TRACE("h = " + std::to_string(h));
    EXPECT_EQ(s["N_flowing"].get<int>(), static_cast<int>(h * 36));  // no grain lost or made
    // One time unit after the lattice was let go at the erase angle: the grains have fallen
    // onto the base and onto one another, so gravity has done work, collisions have taken
    // some of it, and what is left as motion is less than gravity gave.
    const auto& en = s["health"]["energy"];
    const double work = en["gravity_work"].get<double>();
    const double lost = en["diss_normal"].get<double>() + en["diss_tangential"].get<double>() +
                        en["diss_sliding"].get<double>();
    EXPECT_GT(work, 0.0);
    EXPECT_GT(lost, 0.0);
    EXPECT_GT(s["final_kinetic_energy"].get<double>(), 0.0);
    EXPECT_LT(en["d_kinetic"].get<double>(), work);
    // The energy balance closes to the tolerance of the other runs here, and the mean overlap
    // keeps to the stiffness rule of thumb for both the thinnest and the thickest layer.
    EXPECT_LT(std::fabs(s["health"]["energy_residual"].get<double>()), 0.005);
    EXPECT_TRUE(s["health"]["overlap_rule_ok"].get<bool>());
  }
}

TEST(Extremes, BelowThresholdEndsEarlyAsArrested) {
  const std::string text = std::string(kSmall) + R"(
[[stage]]
name = "settle"
theta_deg = 5.0
duration = 20.0
until = "arrested"
)";
  nlohmann::json s;
  ASSERT_EQ(run_small("arrested", {}, &s, text), 0);
  EXPECT_EQ(s["stages"][0]["ended_by"].get<std::string>(), "arrested");
  EXPECT_LT(s["time"].get<double>(), 19.0);
}

TEST(Extremes, FarAboveThresholdAcceleratesWithoutCrashing) {
  nlohmann::json s;
  ASSERT_EQ(run_small("steep", {"flow.theta_deg=60", "protocol.erase_duration=0", "protocol.relax_duration=2",
                                "protocol.measure_duration=0"},
                      &s),
            0);
  // Free acceleration down a 60° slope is g sin θ ≈ 0.87; friction takes part of it.
  const double ke = s["final_kinetic_energy"].get<double>() / s["N_flowing"].get<double>();
  EXPECT_GT(ke, 0.5);
}

TEST(Extremes, GrainFiredIntoThePileDoesNotTunnel) {
  double z_base = 0.0;
  auto e = small_engine({"contact.k_n=5.6e5", "time.n_c=50"}, &z_base);
  // Let the pile settle, then fire the highest grain straight down at 100 sqrt(gd): the
  // collisions last t_c whatever the speed; the overlap reaches about 100 sqrt(m/k_n) = 0.13 d.
  e->advance(static_cast<std::int64_t>(1.0 / e->model().dt));
  EngineState st = e->state();
  std::size_t top = 0;
  for (std::size_t i = 0; i < st.grains.size(); ++i)
    if (!st.grains.fixed[i] && st.grains.x[i].z() > st.grains.x[top].z()) top = i;
  st.grains.v[top] = Vec3(0, 0, -100.0);
  Engine f(std::move(st), e->box(), e->model(), tu::options(1));
  HealthConfig hc;
  hc.interval = 20;
  hc.max_overlap = 0.25;
  HealthObserver health(hc);
  for (int k = 0; k < 300; ++k) {
    f.advance(19);
    f.advance_recording();
    ASSERT_NO_THROW(health.observe(Snapshot{f.view(), 0.0, z_base, "fire", false}));
  }
  for (std::size_t i = 0; i < f.grains().size(); ++i)
    if (!f.grains().fixed[i]) {
      EXPECT_GT(f.grains().x[i].z(), z_base - 0.5);
    }
  EXPECT_LT(std::fabs(health.balance().relative_residual()), 0.03);
  EXPECT_GT(health.balance().diss_normal + health.balance().diss_sliding, 0.5 * 0.5 * 5000.0 * 0.5);
}
