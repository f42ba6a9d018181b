// The live mode's numbers are the profile module's: the same depth bins, Eq. (1) per bin, the
// same depth average, on the same snapshots; and a window of them gives the profile module's
// time average with its block-jackknife errors (the paradox panel, the demo probe).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "classroom/live_session.hpp"
#include "measure/layer_averages.hpp"
#include "measure/profile_observer.hpp"
#include "live_fixture.hpp"

namespace fs = std::filesystem;
using namespace chute;
using namespace chute::testing;

namespace {
// Velocity variance of all flowing grains about their common mean: what live reported as ⟨T⟩
// before, shear profile included.
double whole_layer_variance(const Grains& g) {
  double m = 0;
  Vec3 p = Vec3::Zero(), p2 = Vec3::Zero();
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.fixed[i]) continue;
    m += g.m[i];
    p += g.m[i] * g.v[i];
    p2 += g.m[i] * g.v[i].cwiseProduct(g.v[i]);
  }
  const Vec3 mean = p / m;
  return ((p2 / m) - mean.cwiseProduct(mean)).sum() / 3.0;
}
}  // namespace

TEST(LiveAverages, LiveReportsTheProfileModulesNumbersOfTheSameSnapshot) {
  SteadyFlow f = steady_flow();
  ASSERT_TRUE(f.engine) << "the shared steady-flow run failed";
  const std::string dir = temp_dir("live-averages");
  LiveOptions lo;
  lo.theta_deg = 28.0;
  lo.z_base = f.z_base;
  lo.dir = dir;
  lo.frame_interval = 0.5;
  lo.duration = 3.0;
  lo.read_stdin = false;
  lo.static_page = false;
  LiveSession session(*f.engine, lo, {}, LayerEstimator(f.po.sampler, f.po.est), ParadoxOptions{});
  ASSERT_EQ(session.run(), 0);
  const auto j = read_json(dir + "/live.json");
  // The last frame is the engine's last (recorded) step: give that snapshot to the profile module.
  Snapshot s = session.snapshot();
  s.measuring = true;
  ProfileObserver profiles(f.po, nullptr);
  profiles.observe(s);
  const Derived d = profiles.report().value.der;
  ASSERT_TRUE(std::isfinite(d.T) && d.T > 0);
  EXPECT_DOUBLE_EQ(j["t"].get<double>(), s.time);
  EXPECT_NEAR(j["now"]["T"].get<double>(), d.T, 1e-12 * d.T);
  EXPECT_NEAR(j["now"]["vx"].get<double>(), d.vx, 1e-12 * std::fabs(d.vx));
  EXPECT_NEAR(j["now"]["Zc"].get<double>(), d.Zc, 1e-12 * d.Zc);
  EXPECT_NEAR(j["now"]["chi"].get<double>(), d.chi, 1e-12 * d.chi);
  // The shear profile is not agitation: the old whole-layer variance is many times larger.
  EXPECT_GT(whole_layer_variance(s.grains), 3.0 * d.T);
}

TEST(LiveAverages, AWindowOfSnapshotsIsTheProfileModulesAverageWithItsErrors) {
  SteadyFlow f = steady_flow();
  ASSERT_TRUE(f.engine) << "the shared steady-flow run failed";
  const LayerEstimator est(f.po.sampler, f.po.est);
  LayerWindow window(est, f.po.blocks, 2);
  ProfileOptions po = f.po;
  po.block_samples = 2;
  ProfileObserver profiles(po, nullptr);
  double mean_instant_T = 0;
  const int n = 40;
  for (int k = 0; k < n; ++k) {
    f.engine->advance(40);
    f.engine->advance_recording();
    const Snapshot s = f.measuring();
    profiles.observe(s);
    window.add(s);
    mean_instant_T += est.instant(s).T / n;
  }
  const ProfileReport rep = profiles.report();
  const LayerWindow::Result r = window.result();
  EXPECT_EQ(r.samples, n);
  EXPECT_EQ(r.blocks, rep.blocks);
  EXPECT_NEAR(r.value.T, rep.value.der.T, 1e-12 * rep.value.der.T);
  EXPECT_NEAR(r.value.vx, rep.value.der.vx, 1e-12 * rep.value.der.vx);
  EXPECT_NEAR(r.value.chi, rep.value.der.chi, 1e-12 * rep.value.der.chi);
  EXPECT_NEAR(r.error.T, rep.error.der.T, 1e-9 * rep.error.der.T);
  EXPECT_NEAR(r.error.vx, rep.error.der.vx, 1e-9 * rep.error.der.vx);
  EXPECT_GT(r.error.T, 0.0);
  // A moving window pools like the profile module: over the last 8 snapshots it is the
  // profile module given just those (one snapshot's bins hold few grains, so its own T is
  // biased low: here the mean of the 40 instants is below the pooled T).
  EXPECT_LT(mean_instant_T, r.value.T);
  LayerRolling rolling(est, 8);
  ProfileObserver last8(po, nullptr);
  LayerAverages pooled;
  for (int k = 0; k < 12; ++k) {
    f.engine->advance(40);
    f.engine->advance_recording();
    const Snapshot s = f.measuring();
    pooled = rolling.add(s);
    if (k >= 4) last8.observe(s);
  }
  const Derived d8 = last8.report().value.der;
  EXPECT_EQ(rolling.size(), 8u);
  EXPECT_NEAR(pooled.T, d8.T, 1e-12 * d8.T);
  EXPECT_NEAR(pooled.chi, d8.chi, 1e-12 * d8.chi);
}

TEST(LiveSession, ResetPutsTheGrainsBackWithTheClockRunningOn) {
  SteadyFlow f = steady_flow();
  ASSERT_TRUE(f.engine) << "the shared steady-flow run failed";
  Engine& e = *f.engine;
  const auto start = std::make_shared<EngineState>(e.state());
  const double mu0 = e.model().mu;
  EngineReset reset = [&](const Engine& now) {
    InitialState init;
    init.state = std::make_unique<EngineState>(*start);
    init.state->time = now.time();
    init.state->step = now.step();
    return make_engine(init, f.cfg, 1);
  };
  LiveOptions lo;
  lo.theta_deg = 28.0;
  lo.z_base = f.z_base;
  lo.dir = temp_dir("live-reset");
  lo.read_stdin = false;
  lo.static_page = false;
  LiveSession session(e, lo, {}, LayerEstimator(f.po.sampler, f.po.est), ParadoxOptions{}, reset);
  ASSERT_TRUE(session.apply("set mu 0.9", "test"));
  e.advance(200);
  const double t_before = e.time();
  ASSERT_TRUE(session.apply("reset", "test"));
  const Engine& now = session.engine();
  EXPECT_NE(&now, &e) << "the session runs the engine of the reset";
  EXPECT_DOUBLE_EQ(now.model().mu, mu0);
  EXPECT_GT(now.time(), t_before) << "the clock runs on (reset draws a frame)";
  // The grains are where the lesson started, give or take the one recorded step of the frame.
  double moved = 0;
  for (std::size_t i = 0; i < now.grains().size(); ++i)
    moved = std::max(moved, (now.grains().x[i] - start->grains.x[i]).norm());
  EXPECT_LT(moved, 0.05);
  std::stringstream log;
  log << std::ifstream(lo.dir + "/commands.log").rdbuf();
  EXPECT_NE(log.str().find("reset"), std::string::npos);
}
