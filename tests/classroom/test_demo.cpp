// The classroom demo: its file format and validation, the paradox judgement, and the driver end
// to end on a tiny chute (two μ values side by side) whose summary must quote the runs' numbers.
#include "test_paths.hpp"
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "classroom/demo_driver.hpp"
#include "classroom/demo_file.hpp"
#include "run/configure.hpp"
#include "classroom/demo_sampler.hpp"
#include "vtk_series.hpp"
#include "io/scene.hpp"

namespace fs = std::filesystem;
using namespace chute;

namespace {

const char* kScenePart =
    "seed = 2\n[box]\nlx = 6.0\nly = 6.0\nh = 3.0\n[contact]\nk_n = 5.6e3\n[time]\nn_c = 20\n"
    "[base]\npack_height = 5.0\ncache_dir = \"cache\"\n[flow]\ntheta_deg = 26.0\n"
    "[protocol]\nerase_duration = 1.0\nrelax_duration = 1.0\nmeasure_duration = 6.0\n[output]\nfinal_state = false\n";

std::string error_key(const std::string& demo_table) {
  try {
    parse_demo(kScenePart + demo_table, "/tmp", "test.toml");
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    return e.key + " | " + e.what();
  }
  return "(accepted)";
}

DemoPoint pt(double mu, double vx, double err) {
  DemoPoint p;
  p.mu = mu;
  p.vx = {vx, err};
  return p;
}

}  // namespace

TEST(DemoFile, ParsesListsOverridesAndTheScenePart) {
  const DemoSpec d = parse_demo(
      std::string(kScenePart) + "[demo]\ntitle = \"t\"\nmu = [0.3, 0.5, 1]\nparallel = 3\nframes = 15\n"
      "[[demo.override]]\nmu = 0.3\nset = [\"protocol.relax_duration=9\"]\n",
      "/data/demos", "d.toml");
  ASSERT_EQ(d.mu.size(), 3u);
  EXPECT_DOUBLE_EQ(d.mu[2], 1.0);
  EXPECT_EQ(d.parallel, 3);
  EXPECT_EQ(d.frames, 15);
  EXPECT_EQ(d.threads_per_run, 1);
  const auto s03 = d.sets_for(0.3), s05 = d.sets_for(0.5);
  ASSERT_EQ(s03.size(), 2u);
  EXPECT_EQ(s03[0], "contact.mu=0.29999999999999999");
  EXPECT_EQ(s03[1], "protocol.relax_duration=9");
  EXPECT_EQ(s05.size(), 1u);
  // The [demo] table is gone from the scene part; relative paths now point next to the demo file.
  EXPECT_EQ(d.scene_toml.find("[demo"), std::string::npos);
  EXPECT_NE(d.scene_toml.find("/data/demos/cache"), std::string::npos) << d.scene_toml;
}

TEST(DemoFile, RefusesBadInputNamingTheKey) {
  EXPECT_NE(error_key("[demo]\nmu = [0.3, 1.0]\nparalel = 2\n").find("demo.paralel | "), std::string::npos);
  EXPECT_NE(error_key("[demo]\nmu = [0.3, 1.0]\nparalel = 2\n").find("did you mean 'demo.parallel'"), std::string::npos);
  EXPECT_NE(error_key("[demo]\nmu = [0.3, 120]\n").find("demo.mu[1] | "), std::string::npos);
  EXPECT_NE(error_key("[demo]\nmu = [0.3, 120]\n").find("[0, 100]"), std::string::npos);
  EXPECT_NE(error_key("[demo]\nmu = [0.3, 0.3]\n").find("appears twice"), std::string::npos);
  EXPECT_NE(error_key("[demo]\nmu = [0.3]\n").find("2 to 8"), std::string::npos);
  EXPECT_NE(error_key("[demo]\nmu = \"0.3\"\n").find("not an array"), std::string::npos);
  EXPECT_NE(error_key("[demo]\nparallel = 2\n").find("demo.mu | demo.mu: missing"), std::string::npos);
  EXPECT_NE(error_key("[demo]\nmu = [0.3, 1]\nparallel = 0\n").find("demo.parallel | "), std::string::npos);
  EXPECT_NE(error_key("[demo]\nmu = [0.3, 1]\ncolor = \"red\"\n").find("\"sliding\""), std::string::npos);
  EXPECT_NE(error_key("[demo]\nmu = [0.3, 1]\n[[demo.override]]\nmu = 0.7\n").find("demo.override[0].mu | "),
            std::string::npos);
  EXPECT_NE(error_key("[demo]\nmu = [0.3, 1]\n[[demo.override]]\nmu = 1\nsets = []\n").find("did you mean 'demo.override[].set'"),
            std::string::npos);
  EXPECT_NE(error_key("").find("demo | demo: missing"), std::string::npos);
  // contact.mu would contradict the per-panel values.
  try {
    parse_demo("[demo]\nmu = [0.3, 1]\n[contact]\nmu = 0.5\n", "/tmp", "x.toml");
    ADD_FAILURE() << "accepted contact.mu";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key, "contact.mu");
  }
}

TEST(DemoJudge, NonMonotonicOnlyBeyondTheErrorBars) {
  // Falls to 0.5, rises to 1: both gaps (0.3 and 0.5) exceed the sum of the bars (0.1).
  DemoTrend t = trend({pt(0.3, 3.0, 0.05), pt(0.5, 2.7, 0.05), pt(1.0, 3.2, 0.05)}, &DemoPoint::vx);
  EXPECT_EQ(t.i_min, 1u);
  EXPECT_TRUE(t.falls);
  EXPECT_TRUE(t.rises);
  EXPECT_TRUE(t.non_monotonic());
  EXPECT_NEAR(t.z_rise, 0.5 / std::hypot(0.05, 0.05), 1e-9);
  // Same values, bars too wide for the fall (0.3 < 0.2 + 0.2): only the rise counts.
  t = trend({pt(0.3, 3.0, 0.2), pt(0.5, 2.7, 0.2), pt(1.0, 3.2, 0.05)}, &DemoPoint::vx);
  EXPECT_FALSE(t.falls);
  EXPECT_TRUE(t.rises);
  EXPECT_FALSE(t.non_monotonic());
  // Unknown errors never count as beyond the bars.
  t = trend({pt(0.3, 3.0, NAN), pt(0.5, 2.0, NAN), pt(1.0, 4.0, NAN)}, &DemoPoint::vx);
  EXPECT_FALSE(t.falls || t.rises);
  // Monotonic decrease: the minimum is the last point, nothing rises.
  t = trend({pt(0.3, 3.0, 0.01), pt(0.5, 2.7, 0.01), pt(1.0, 2.0, 0.01)}, &DemoPoint::vx);
  EXPECT_EQ(t.i_min, 2u);
  EXPECT_FALSE(t.rises);
}

// The notes quote the relative change of ⟨V_x⟩ between the halves of the window: from the
// regime check in a run's summary, whose `averages_drift` is the profile module's slope per unit
// time (another quantity); from the sampler's own averages_drift in a demo-probe folder.
TEST(DemoDriver, DriftIsTheChangeBetweenTheHalvesNotTheSlope) {
  nlohmann::json run = {{"averages", {{"vx", 3.0}, {"T", 0.1}}},
                        {"averages_err", {{"vx", 0.01}, {"T", 0.001}}},
                        {"averages_drift", {{"vx", 0.51}, {"T", -0.2}}},
                        {"regime_detail", {{"drift_vx", 0.004}}},
                        {"demo_sampler", {{"averages_drift", {{"vx", 0.03}, {"T", 0.02}}}}}};
  EXPECT_DOUBLE_EQ(point_from_summary(0.5, run).drift_vx, 0.004);
  run.erase("averages");  // a probe folder: the sampler's averages and its own drift
  run["demo_sampler"]["averages"] = {{"vx", 3.0}, {"T", 0.1}};
  EXPECT_DOUBLE_EQ(point_from_summary(0.5, run).drift_vx, 0.03);
  EXPECT_DOUBLE_EQ(point_from_summary(0.5, run).drift_T, 0.02);
}

TEST(DemoDriver, TinyDemoEndToEnd) {
  const fs::path d = fs::temp_directory_path() / ("chutelab-demo-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "tiny.toml") << kScenePart << "[demo]\ntitle = \"tiny demo\"\nmu = [0.2, 1.0]\nframes = 3\n"
                                 << "[[demo.override]]\nmu = 1.0\nset = [\"flow.theta_deg=27\"]\n";
  DemoArgs a;
  a.file = (d / "tiny.toml").string();
  a.out = (d / "out").string();
  a.quiet = true;
  DemoResult r;
  ASSERT_EQ(run_demo(a, &r), 0);
  for (const char* f : {"demo.json", "table.md", "summary.txt", "flow.toml", "mu_0.2/summary.json",
                        "mu_1/summary.json", "mu_1/scene.toml"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  std::stringstream txt;
  txt << std::ifstream(d / "out" / "summary.txt").rdbuf();
  EXPECT_EQ(txt.str(), r.summary);
  ASSERT_EQ(r.points.size(), 2u);
  for (const char* mu : {"mu_0.2", "mu_1"}) {
    const auto s = nlohmann::json::parse(std::ifstream(d / "out" / mu / "summary.json"));
    // Each run got its own μ (and the override), and the summary quotes its numbers.
    const double m = s["mu"].get<double>();
    EXPECT_DOUBLE_EQ(m, std::string(mu) == "mu_1" ? 1.0 : 0.2);
    EXPECT_DOUBLE_EQ(s["theta_deg"].get<double>(), std::string(mu) == "mu_1" ? 27.0 : 26.0);
    const Measured vx{s["averages"]["vx"].get<double>(), s["averages_err"]["vx"].get<double>()};
    const Measured T{s["averages"]["T"].get<double>(), s["averages_err"]["T"].get<double>()};
    EXPECT_GT(vx.v, 0.0);
    EXPECT_GT(vx.err, 0.0);
    EXPECT_NE(txt.str().find(fmt_measured(vx)), std::string::npos) << fmt_measured(vx) << "\n" << txt.str();
    EXPECT_NE(txt.str().find(fmt_measured(T)), std::string::npos) << fmt_measured(T);
    EXPECT_NE(txt.str().find(fmt_value(s["averages"]["chi"].get<double>(), 2)), std::string::npos);
  }
  // More friction, fewer sliding contacts: true even in this tiny chute.
  EXPECT_GT(r.points[0].chi.v, r.points[1].chi.v);
  EXPECT_NE(txt.str().find("fewer sliding contacts"), std::string::npos) << txt.str();
  EXPECT_NE(txt.str().find("sliding contacts dissipate"), std::string::npos);
  // The split quoted is the profile module's exact one (energy tallies over the window).
  for (std::size_t k = 0; k < 2; ++k) {
    const auto s = nlohmann::json::parse(std::ifstream(d / "out" / (k ? "mu_1" : "mu_0.2") / "summary.json"));
    const auto& ex = s["dissipation"]["exact"];
    const double sl = ex["sliding"].get<double>(), no = ex["normal"].get<double>(), ta = ex["tangential"].get<double>();
    ASSERT_GT(sl + no + ta, 0.0);
    EXPECT_NEAR(r.points[k].sliding_share, sl / (sl + no + ta), 1e-12);
    EXPECT_NEAR(r.points[k].sliding_share + r.points[k].normal_share, 1.0, 1e-12);  // γ_t = 0
    char pct[32];
    std::snprintf(pct, sizeof pct, "%.0f %% / %.0f %%", 100 * r.points[k].sliding_share, 100 * r.points[k].normal_share);
    EXPECT_NE(txt.str().find(pct), std::string::npos) << pct << "\n" << txt.str();
  }
  const auto dj = nlohmann::json::parse(std::ifstream(d / "out" / "demo.json"));
  EXPECT_EQ(dj["runs"].size(), 2u);
  EXPECT_TRUE(dj["verdict"].contains("vx_non_monotonic"));
  // The headline says "faster and hotter" only when both trends were measured to turn up.
  const bool paradox = dj["verdict"]["vx_non_monotonic"].get<bool>() && dj["verdict"]["T_non_monotonic"].get<bool>();
  EXPECT_EQ(txt.str().find("faster and hotter") != std::string::npos, paradox) << txt.str();
  EXPECT_NE(txt.str().find(demo_headline(r.points)), std::string::npos);
  // The pictures: every panel's frames at the same simulated times, with the contact network
  // for ParaView; one figure of both panels under one header.
  std::vector<double> t0, t1;
  for (const auto& f : read_series((d / "out" / "mu_0.2").string())) t0.push_back(f.time);
  for (const auto& f : read_series((d / "out" / "mu_1").string())) t1.push_back(f.time);
  EXPECT_EQ(t0.size(), 3u);
  EXPECT_EQ(t0, t1);
  EXPECT_TRUE(fs::exists(d / "out" / "mu_1" / "vtk" / "contacts_000000.vtp"));
  if (fs::exists(d / "out" / "panels.png")) {
    EXPECT_TRUE(fs::exists(d / "out" / "movie.mp4"));
    EXPECT_GT(fs::file_size(d / "out" / "panels.png"), 10000u);
  }
  // The folder is not overwritten without --force.
  EXPECT_EQ(run_demo(a, nullptr), 2);
  fs::remove_all(d);
}

TEST(DemoFile, ShippedDemoIsValidAndShowsTheRange) {
  const DemoSpec d = read_demo_file(std::string(test_paths::scenes) + "/demo/mu_paradox.toml");
  ASSERT_GE(d.mu.size(), 3u);
  const auto [lo, hi] = std::minmax_element(d.mu.begin(), d.mu.end());
  EXPECT_LE(*lo, 0.3);
  EXPECT_GE(*hi, 0.9);
  EXPECT_TRUE(std::any_of(d.mu.begin(), d.mu.end(), [](double m) { return std::fabs(m - 0.5) <= 0.1; }));
  // The movie shows the flow: frames close in time (a grain moves well under a diameter between
  // them: ⟨V_x⟩ ≤ 3.3 in this demo), at least 8 s long.
  EXPECT_LE(d.frame_interval, 0.2);
  EXPECT_GE(d.frames / double(d.fps), 8.0);
  EXPECT_EQ(d.color, "sliding");
  // Every panel's scene is valid (as the demo checks before it runs anything).
  for (double mu : d.mu) {
    const Scene s = Scene::from_string(d.scene_toml, d.sets_for(mu), "panel");
    EXPECT_DOUBLE_EQ(s.num("contact.mu"), mu);
    EXPECT_NO_THROW(chute_config(s));
  }
  const Scene live = Scene::from_file(std::string(test_paths::scenes) + "/demo/live.toml");
  EXPECT_NO_THROW(chute_config(live));
}
