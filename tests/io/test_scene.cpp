// Scene parsing: defaults, overrides, and errors that name the key, the value and the range.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#include "run/configure.hpp"
#include "io/scene.hpp"
#include "io/scene_schema.hpp"

#include <fstream>
#include <sstream>

using namespace chute;

namespace {
std::string error_of(const std::string& toml, const std::vector<std::string>& sets = {}) {
  try {
    Scene s = Scene::from_string(toml, sets);
    chute_config(s);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Scene, DefaultsAreThePapers) {
  Scene s = Scene::from_string("");
  EXPECT_DOUBLE_EQ(s.num("contact.k_n"), 5.6e6);
  EXPECT_DOUBLE_EQ(s.num("contact.e_n"), 0.88);
  EXPECT_DOUBLE_EQ(s.num("contact.mu"), 0.5);
  EXPECT_NEAR(s.num("contact.kt_over_kn"), 2.0 / 7.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.num("box.lx"), 25.3);
  EXPECT_DOUBLE_EQ(s.num("box.ly"), 20.0);
  const ChuteConfig c = chute_config(s);
  EXPECT_NEAR(c.model.dt, c.t_contact / 50.0, 1e-15);
  ASSERT_EQ(c.stages.size(), 3u);
  EXPECT_DOUBLE_EQ(c.stages[0].theta_deg, 40.0);
  EXPECT_TRUE(c.stages[2].measure);
}

TEST(Scene, OverridesApply) {
  Scene s = Scene::from_string("[contact]\nmu = 0.3\n", {"contact.mu=0.7", "flow.theta_deg=26", "name=abc"});
  EXPECT_DOUBLE_EQ(s.num("contact.mu"), 0.7);
  EXPECT_DOUBLE_EQ(s.num("flow.theta_deg"), 26.0);
  EXPECT_EQ(s.str("name"), "abc");
  Scene st = Scene::from_string("[[stage]]\ntheta_deg = 30\n[[stage]]\ntheta_deg = 20\n", {"stage[1].theta_deg=22"});
  EXPECT_DOUBLE_EQ(st.stage_num(1, "theta_deg"), 22.0);
  EXPECT_DOUBLE_EQ(st.stage_num(0, "duration"), 10.0);  // default filled in
}

TEST(Scene, ResolvedSceneRoundTrips) {
  Scene s = Scene::from_string("[contact]\nmu = 0.3\n");
  Scene t = Scene::from_string(s.resolved_toml());
  for (const char* k : {"contact.mu", "contact.k_n", "box.lx", "time.n_c", "protocol.measure_duration"})
    EXPECT_DOUBLE_EQ(s.num(k), t.num(k)) << k;
  Scene c = Scene::from_string("[time]\ndt = 1e-4\n[[stage]]\ntheta_deg = 30\n");
  Scene d = Scene::from_string(c.resolved_toml());
  EXPECT_DOUBLE_EQ(d.num("time.dt"), 1e-4);
  EXPECT_EQ(d.stage_count(), 1u);
  EXPECT_DOUBLE_EQ(d.stage_num(0, "theta_deg"), 30.0);
}

TEST(Scene, ErrorsNameKeyValueAndRange) {
  EXPECT_NE(error_of("[contact]\nmuu = 0.3\n").find("did you mean 'contact.mu'"), std::string::npos);
  const std::string range = error_of("[contact]\nmu = -1.0\n");
  EXPECT_NE(range.find("contact.mu"), std::string::npos);
  EXPECT_NE(range.find("-1"), std::string::npos);
  EXPECT_NE(range.find("[0, 100]"), std::string::npos);
  EXPECT_NE(error_of("[contact]\nk_n = \"stiff\"\n").find("is not a number"), std::string::npos);
  EXPECT_NE(error_of("[contact]\ne_n = nan\n").find("not finite"), std::string::npos);
  EXPECT_NE(error_of("[time]\ndt = 1e-4\nn_c = 50\n").find("both given"), std::string::npos);
  EXPECT_NE(error_of("[contact]\ndamping = \"viscous\"\n").find("one of"), std::string::npos);
  EXPECT_NE(error_of("[grains]\nd_min = 1.0\nd_max = 1.0\n", {"grains.d_min=0.95", "grains.d_max=1.0"}), "x");
  EXPECT_NE(error_of("[box]\nlx = 4.5\n[neighbor]\nskin = 0.5\n").find("three neighbour cells"), std::string::npos);
  EXPECT_NE(error_of("[time]\nn_c = 2\n").find("time.n_c"), std::string::npos);
}

TEST(Scene, TimeStepBeyondStabilityIsRefusedWithTheBound) {
  // k_n = 5.6e4, lightest pair meff ≈ 0.36: ω ≈ 394, bound ≈ 2/ω (1 + ζ² )^½ − ζ ≈ 4.7e-3.
  const std::string base = "[contact]\nk_n = 5.6e4\n";
  const StepLimits lim = step_limits(chute_config(Scene::from_string(base)).model, 0.9, 1.1);
  EXPECT_EQ(error_of(base + "[time]\ndt = " + std::to_string(0.999 * lim.dt_stable) + "\n"), "");
  EXPECT_EQ(error_of(base + "[time]\ndt = " + std::to_string(0.5 * lim.dt_stable) + "\n"), "");
  const std::string e = error_of(base + "[time]\ndt = " + std::to_string(1.01 * lim.dt_stable) + "\n");
  EXPECT_NE(e.find("time.dt"), std::string::npos);
  EXPECT_NE(e.find("stability bound"), std::string::npos);
}

TEST(Scene, DocsListEveryKey) {
  std::ifstream f(std::string(test_paths::source_dir) + "/docs/scenes.md");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string doc = ss.str();
  for (const auto& k : scene_schema())
    EXPECT_NE(doc.find("`" + k.path + "`"), std::string::npos)
        << k.path << " is missing from docs/scenes.md: run scripts/gen-docs.sh";
}
