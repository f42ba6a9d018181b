// `chutelab check` makes every check `run` makes (run/preflight.hpp), and `run` makes nothing on
// disk before they pass: initial_state read and compared with the scene, contradictions between
// keys, the run folder. Each case: exit code 2, the message, nothing made or changed.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "run_util.hpp"

namespace chute {
namespace {

namespace fs = std::filesystem;
using namespace testing_util;


// A finished tiny run (its final_state.h5 is the initial_state of the cases below).
std::string finished_run() {
  std::string out;
  const std::string d = shared_run("preflight", tiny_scene(0.5, 0.5, 0.5), {"-j1", "-q"}, &out);
  EXPECT_FALSE(d.empty()) << out;
  return d;
}

struct Case {
  std::string dir, scene, out;
  explicit Case(const std::string& name, const std::string& extra = "")
      : dir(fresh_dir("pre-" + name)), scene(dir + "/scene.toml"), out(dir + "/run") {
    write_file(scene, extra + tiny_scene());
  }
  ~Case() { fs::remove_all(dir); }
  // check and run both refuse with code 2 and every expected piece; nothing appears.
  void refused(const std::vector<std::string>& extra, const std::vector<std::string>& expect) const {
    const auto before = listing(dir);
    for (const char* cmd : {"check", "run"}) {
      std::vector<std::string> args{cmd, scene, "-o", out, "-j", "1"};
      if (std::string(cmd) == "run") args.push_back("-q");
      args.insert(args.end(), extra.begin(), extra.end());
      std::string o;
      EXPECT_EQ(run_cli(args, &o, {}, 120), 2) << cmd << ": " << o;
      for (const auto& s : expect) EXPECT_TRUE(has(o, s)) << cmd << ": missing '" << s << "' in: " << o;
      EXPECT_EQ(listing(dir), before) << cmd << " changed the disk";
    }
  }
};

TEST(Preflight, InitialStateThatIsAFolder) {
  Case c("folder", "initial_state = \"/tmp\"\n");
  c.refused({}, {"initial_state", "'/tmp' is not a regular file"});
}

TEST(Preflight, InitialStateThatIsTextOrTruncated) {
  Case c("text", "initial_state = \"state.h5\"\n");
  write_file(c.dir + "/state.h5", "this is not a state\n");
  c.refused({}, {"initial_state", "cannot read '" + c.dir + "/state.h5' as a LAMMPS data file"});
  // Half a real state file: HDF5 signature, then nothing.
  const std::string full = read_file(finished_run() + "/final_state.h5");
  write_file(c.dir + "/state.h5", full.substr(0, full.size() / 2));
  c.refused({}, {"initial_state", "cannot read '" + c.dir + "/state.h5'"});
}

TEST(Preflight, InitialStateWithAnotherBox) {
  Case c("box", "initial_state = \"" + finished_run() + "/final_state.h5\"\n");
  c.refused({"--set", "box.lx=7"}, {"initial_state", "the state's box 6 x 6 differs from the scene's box.lx x box.ly = 7 x 6"});
}

TEST(Preflight, InitialStateWithGrainsOutsideTheScenesDiameters) {
  Case c("radii", "initial_state = \"" + finished_run() + "/final_state.h5\"\n");
  c.refused({"--set", "grains.d_min=1.0", "--set", "grains.d_max=1.05"},
            {"initial_state", "have diameters", "outside the scene's grains.d_min = 1 to grains.d_max = 1.05"});
}

TEST(Preflight, ContradictionsBetweenKeys) {
  Case c("semantic");
  c.refused({"--set", "profiles.bulk_lo=0.8", "--set", "profiles.bulk_hi=0.3"},
            {"profiles.bulk_lo", "value 0.8 is not below profiles.bulk_hi = 0.3"});
  c.refused({"--set", "box.h=0"}, {"box.h", "value 0 gives no flowing grains"});
  c.refused({"--set", "profiles.z_max=2"}, {"profiles.z_max", "value 2 d is not above the flow's top (box.h = 3 d)"});
  c.refused({"--set", "protocol.measure_duration=0", "--set", "profiles.enabled=true"},
            {"profiles.enabled", "protocol.measure_duration is 0", "nothing would be measured"});
}

TEST(Preflight, RunFolderProblemsAreFoundByCheckToo) {
  Case c("folder-out");
  fs::create_directories(c.out);
  write_file(c.out + "/summary.json", "precious");
  c.refused({}, {"run folder '" + c.out + "' already exists; use --force"});
  EXPECT_EQ(read_file(c.out + "/summary.json"), "precious");
  write_file(c.dir + "/plain", "x");
  std::string o;
  EXPECT_EQ(run_cli({"check", c.scene, "-o", c.dir + "/plain/run"}, &o, {}, 60), 2);
  EXPECT_TRUE(has(o, "cannot create run folder '" + c.dir + "/plain/run'")) << o;
  EXPECT_EQ(run_cli({"check", c.scene, "-o", "/proc/chutelab-check"}, &o, {}, 60), 2);
  EXPECT_TRUE(has(o, "cannot create run folder '/proc/chutelab-check'")) << o;
}

// check prints the grain counts the run really has: the scene's for a poured base, the file's
// for an initial_state.
TEST(Preflight, CheckPrintsTheGrainCountsOfTheRun) {
  const std::string run = finished_run();
  const auto sum = nlohmann::json::parse(read_file(run + "/summary.json"));
  Case c("counts", "initial_state = \"" + run + "/final_state.h5\"\n");
  std::string o;
  ASSERT_EQ(run_cli({"check", c.scene, "-o", c.out}, &o, {}, 60), 0) << o;
  const std::string expect = std::to_string(sum["N_flowing"].get<long>()) + " flowing grains + " +
                             std::to_string(sum["N_base"].get<long>()) + " base grains";
  EXPECT_TRUE(has(o, expect)) << "expected '" << expect << "' in: " << o;
  EXPECT_TRUE(has(o, ": valid; the run would write " + c.out)) << o;
  EXPECT_FALSE(fs::exists(c.out));
  Case fresh("counts-fresh");
  ASSERT_EQ(run_cli({"check", fresh.scene, "-o", fresh.out}, &o, {}, 60), 0) << o;
  EXPECT_TRUE(has(o, std::to_string(sum["N_flowing"].get<long>()) + " flowing grains")) << o;
  EXPECT_FALSE(fs::exists(fresh.out));
}

}  // namespace
}  // namespace chute
