// A tiny chute end to end through the real binary: run folder, summary, state, errors.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/state_file.hpp"
#include "tiny_chute.hpp"

namespace fs = std::filesystem;
using namespace chute;

namespace {
using Tmp = chute::testing::TestFolder;

const std::string kTinyScene = chute::testing::tiny_poured_chute(R"([flow]
theta_deg = 28.0
[protocol]
erase_duration = 1.0
relax_duration = 1.0
measure_duration = 1.0
)");

int run(const std::string& args, std::string* out = nullptr) {
  const std::string log = (fs::temp_directory_path() / ("chutelab-test-out-" + std::to_string(::getpid()))).string();
  const int rc = std::system((std::string(test_paths::binary) + " " + args + " > " + log + " 2>&1").c_str());
  if (out) {
    std::ifstream f(log);
    std::stringstream ss;
    ss << f.rdbuf();
    *out = ss.str();
  }
  fs::remove(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
}  // namespace

TEST(ChuteRun, TinySceneWritesAValidRunFolder) {
  Tmp t;
  const auto scene = t.dir / "tiny.toml";
  std::ofstream(scene) << kTinyScene;
  const auto out = t.dir / "run";
  std::string log;
  ASSERT_EQ(run("run " + scene.string() + " --out " + out.string() + " -j 1 --set base.cache_dir=" +
                    (t.dir / "cache").string(), &log), 0) << log;
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  ASSERT_TRUE(fs::exists(out / "scene.toml"));
  ASSERT_TRUE(fs::exists(out / "final_state.h5"));
  const auto j = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  for (const char* k : {"version", "seed", "N_flowing", "N_base", "H_nominal", "theta_deg", "mu", "k_n",
                        "e_n", "dt", "stages", "wall_s", "particle_steps_per_s", "final_kinetic_energy"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["N_flowing"].get<int>(), 108);  // H lx ly = 3 · 36
  EXPECT_GT(j["N_base"].get<int>(), 40);
  EXPECT_DOUBLE_EQ(j["theta_deg"].get<double>(), 28.0);
  EXPECT_EQ(j["stages"].size(), 3u);
  StateMeta meta;
  const EngineState s = read_state((out / "final_state.h5").string(), &meta);
  EXPECT_EQ(s.grains.size(), 108u + j["N_base"].get<std::size_t>());
  EXPECT_DOUBLE_EQ(meta.box.lx, 6.0);
  EXPECT_NEAR(s.time, 3.0, 0.01);

  // The base is cached: the second run reuses it and, same seed and threads, is bit-identical.
  const auto out2 = t.dir / "run2";
  ASSERT_EQ(run("run " + scene.string() + " --out " + out2.string() + " -j 1 --set base.cache_dir=" +
                    (t.dir / "cache").string(), &log), 0) << log;
  const auto j2 = nlohmann::json::parse(std::ifstream(out2 / "summary.json"));
  EXPECT_EQ(j2["base_source"].get<std::string>().rfind("cache:", 0), 0u);
  const EngineState s2 = read_state((out2 / "final_state.h5").string());
  ASSERT_EQ(s2.grains.size(), s.grains.size());
  for (std::size_t i = 0; i < s.grains.size(); ++i) {
    EXPECT_EQ(s.grains.x[i], s2.grains.x[i]);
    EXPECT_EQ(s.grains.v[i], s2.grains.v[i]);
  }

  // An existing run folder is not overwritten without --force.
  ASSERT_EQ(run("run " + scene.string() + " --out " + out.string(), &log), 2);
  EXPECT_NE(log.find("--force"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "final_state.h5"));
}

TEST(ChuteRun, BadScenesGiveNamedErrors) {
  Tmp t;
  const auto scene = t.dir / "tiny.toml";
  std::ofstream(scene) << kTinyScene;
  std::string log;
  EXPECT_EQ(run("check " + scene.string() + " --set contact.muu=0.2", &log), 2);
  EXPECT_NE(log.find("contact.muu"), std::string::npos);
  EXPECT_NE(log.find("did you mean 'contact.mu'"), std::string::npos);
  EXPECT_EQ(run("check " + scene.string() + " --set box.h=-3", &log), 2);
  EXPECT_NE(log.find("box.h"), std::string::npos);
  EXPECT_EQ(run("check " + scene.string() + " --set time.dt=0.5", &log), 2);
  EXPECT_NE(log.find("both given"), std::string::npos);  // the scene also sets n_c
  EXPECT_EQ(run("check " + scene.string() + " --set time.dt=0.5 --set time.n_c=0", &log), 2);
  EXPECT_NE(log.find("stability bound"), std::string::npos);
  EXPECT_EQ(run("run " + scene.string() + " --out " + (t.dir / "x").string() + " --set contact.e_n=2", &log), 2);
  EXPECT_NE(log.find("contact.e_n"), std::string::npos);
  EXPECT_FALSE(fs::exists(t.dir / "x" / "summary.json"));
  EXPECT_EQ(run("check " + scene.string(), &log), 0) << log;
}
