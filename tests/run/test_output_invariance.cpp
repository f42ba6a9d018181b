// Output never changes the trajectory: a run writing everything it can (checkpoints, health
// checks on record steps, and whichever of profiles, time series, VTK frames and PNG snapshots
// this build's schema offers, all at short intervals) ends bit for bit where a run writing only
// its final state ends.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/checkpoint.hpp"
#include "io/scene_schema.hpp"
#include "run_util.hpp"

namespace chute {
namespace {

namespace fs = std::filesystem;
using namespace testing_util;

// key=value for every output key of the schema: on (short intervals) or off.
std::vector<std::string> output_settings(bool on, std::vector<std::string>* enabled) {
  struct Opt {
    const char* key;
    const char* on;
    const char* off;
  };
  const std::vector<Opt> opts = {
      {"checkpoint.interval", "0.3", "0"},        {"health.interval", "0.05", "1e6"},
      {"profiles.enabled", "true", "false"},      {"profiles.interval", "0.05", "1e4"},
      {"timeseries.interval", "0.05", "1e4"},       {"output.vtk_interval", "0.5", "0"},
      {"output.snapshot_interval", "1.5", "0"},   {"output.snapshot_width", "64", "64"},
      {"output.snapshot_height", "48", "48"},
  };
  std::vector<std::string> sets;
  for (const auto& o : opts) {
    if (!find_key(o.key)) continue;  // not in this build (yet)
    sets.push_back("--set");
    sets.push_back(std::string(o.key) + "=" + (on ? o.on : o.off));
    if (enabled && on) enabled->push_back(o.key);
  }
  return sets;
}

TEST(OutputInvariance, EveryOutputLeavesTheTrajectoryBitIdentical) {
  const std::string dir = fresh_dir("output-invariance");
  write_file(dir + "/scene.toml", tiny_scene(1.0, 1.0, 2.0));
  std::vector<std::string> enabled;
  std::string out;
  for (int threads : {1, 2}) {
    const std::string quiet = dir + "/quiet" + std::to_string(threads), loud = dir + "/loud" + std::to_string(threads);
    std::vector<std::string> a{"run", dir + "/scene.toml", "-o", quiet, "-q", "-j" + std::to_string(threads)};
    std::vector<std::string> b{"run", dir + "/scene.toml", "-o", loud, "-q", "-j" + std::to_string(threads)};
    for (auto& s : output_settings(false, nullptr)) a.push_back(s);
    enabled.clear();
    for (auto& s : output_settings(true, &enabled)) b.push_back(s);
    ASSERT_EQ(run_cli(a, &out), 0) << out;
    ASSERT_EQ(run_cli(b, &out), 0) << out;
    std::string list;
    for (auto& k : enabled) list += " " + k;
    std::printf("threads %d, outputs on:%s\n", threads, list.c_str());
    // The loud run did write: checkpoints at least.
    EXPECT_FALSE(list_checkpoints(loud + "/checkpoints").empty());
    EXPECT_TRUE(list_checkpoints(quiet + "/checkpoints").empty());
    EXPECT_GT(h5_dataset_count(quiet + "/final_state.h5"), 15u);
    // Everything but the resolved scene (which differs in the output keys) is the same.
    EXPECT_EQ(h5_differences(quiet + "/final_state.h5", loud + "/final_state.h5", {"scene"}), "") << list;
    const auto sa = nlohmann::json::parse(read_file(quiet + "/summary.json"));
    const auto sb = nlohmann::json::parse(read_file(loud + "/summary.json"));
    for (const char* k : {"steps", "time", "neighbor_builds", "final_kinetic_energy", "final_rotational_energy"})
      EXPECT_EQ(sa[k], sb[k]) << k;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace chute
