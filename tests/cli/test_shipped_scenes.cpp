// Every scene and sweep file shipped under scenes/ is valid for today's schema: a sweep file
// passes `chutelab sweep --dry-run` (every point validated), a scene `chutelab check`, so a key
// renamed or mistyped in a committed file fails here rather than hours into a long run. (Demo
// files, scenes with a [demo] table, are run by the demo's own tests.)
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "run_util.hpp"

namespace chute {
namespace {

namespace fs = std::filesystem;
using namespace testing_util;

TEST(ShippedScenes, EverySceneAndSweepFileValidates) {
  const fs::path root = fs::path(test_paths::source_dir) / "scenes";
  int sweeps = 0, scenes = 0;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.path().extension() != ".toml") continue;
    const std::string text = read_file(e.path().string());
    if (text.find("\n[demo]") != std::string::npos) continue;
    const bool sweep = text.find("\n[[vary]]") != std::string::npos || text.rfind("base = ", 0) == 0 ||
                       text.find("\nbase = ") != std::string::npos;
    std::string out;
    const int rc = sweep ? run_cli({"sweep", e.path().string(), "--dry-run"}, &out)
                         : run_cli({"check", e.path().string()}, &out);
    EXPECT_EQ(rc, 0) << e.path() << ":\n" << out;
    ++(sweep ? sweeps : scenes);
  }
  // The reproduction's sweeps and the paper's scenes are among them.
  EXPECT_GE(sweeps, 10);
  EXPECT_GE(scenes, 5);
}

}  // namespace
}  // namespace chute
