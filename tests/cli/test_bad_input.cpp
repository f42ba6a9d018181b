// Bad input, through the real binary: every case must exit with code 2 and a message naming
// the key, the value and what is allowed, before anything is written (no run folder appears).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "run_util.hpp"

namespace chute {
namespace {

namespace fs = std::filesystem;
using namespace testing_util;

struct BadCase {
  const char* name;
  std::string scene;               // appended to a valid tiny scene ("" = the tiny scene itself)
  std::vector<std::string> extra;  // more arguments (--set ...)
  std::vector<std::string> expect; // substrings of the message
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }  // readable test lists

// A valid scene: the bad part is added in a table of its own or through --set.
std::string valid() { return tiny_scene(); }

std::vector<BadCase> cases() {
  const std::string v = valid();
  auto with = [&](const std::string& extra) { return v + extra; };
  auto set = [](const std::string& kv) { return std::vector<std::string>{"--set", kv}; };
  return {
      // ---- unknown keys, with did-you-mean ----
      {"unknown_top_level", "sed = 3\n" + v, {}, {"sed", "unknown key", "did you mean 'seed'"}},
      {"unknown_in_section", with("[neighbor]\nskn = 0.3\n"), {}, {"neighbor.skn", "did you mean 'neighbor.skin'"}},
      {"unknown_section", with("[contakt]\nk_n = 5\n"), {}, {"contakt", "unknown key", "chutelab keys"}},
      {"unknown_in_stage", "[[stage]]\nthetta_deg = 3\n", {}, {"stage[0].thetta_deg", "did you mean"}},
      {"unknown_via_set", v, set("contact.muu=0.3"), {"contact.muu", "did you mean 'contact.mu'"}},
      // ---- wrong types ----
      {"string_for_number", v, set("box.lx=wide"), {"box.lx", "\"wide\"", "is not a number", "[4, 10000] d"}},
      {"number_for_bool", with("[neighbor]\nsort = 1\n"), {}, {"neighbor.sort", "value 1 is not a boolean", "true or false"}},
      {"float_for_integer", "seed = 1.5\n[box]\nlx = 6.0\n", {}, {"seed", "1.5", "is not an integer"}},
      {"number_for_string", v, set("contact.damping=3"), {"contact.damping", "is not a string", "\"restitution\""}},
      {"unknown_choice", v, set("contact.damping=viscous"), {"contact.damping", "\"viscous\"", "one of \"restitution\" \"per_mass\" \"none\""}},
      {"table_for_value", "[contact.k_n]\nx = 1\n", {}, {"contact.k_n", "(a table) is not a number"}},
      {"value_for_section", "box = 5\n", {}, {"box", "value 5 given for a section", "[box] table"}},
      {"array_for_number", v, set("box.ly=[6, 6]"), {"box.ly", "(an array) is not a number"}},
      {"stage_not_tables", "stage = 5\n", {}, {"stage", "array of tables"}},
      {"bad_stage_choice", "[[stage]]\nuntil = \"forever\"\n", {}, {"stage[0].until", "\"forever\"", "one of \"duration\""}},
      // ---- out of range, negative sizes, NaN ----
      {"restitution_above_one", v, set("contact.e_n=1.5"), {"contact.e_n", "1.5", "out of range", "[0.01, 1]"}},
      {"inclination_above_89", v, set("flow.theta_deg=95"), {"flow.theta_deg", "95", "[0, 89] deg"}},
      {"negative_box_length", v, set("box.lx=-6"), {"box.lx", "-6", "out of range", "[4, 10000]"}},
      {"negative_diameter", v, set("grains.d_min=-0.9"), {"grains.d_min", "-0.9", "[0.5, 1] d"}},
      {"negative_height", v, set("box.h=-3"), {"box.h", "-3", "[0, 500] d"}},
      {"n_c_too_small", v, set("time.n_c=2"), {"time.n_c", "value 2", "below 4 steps per contact", "allowed: [4, 1e6]"}},
      {"keep_zero", v, set("checkpoint.keep=0"), {"checkpoint.keep", "value 0", "[1, 1000]"}},
      {"nan_stiffness", v, set("contact.k_n=nan"), {"contact.k_n", "nan", "is not finite"}},
      {"nan_in_file", with("[grains]\nd_max = nan\n"), {}, {"grains.d_max", "nan", "is not finite"}},
      {"infinite_time_step", v, set("time.dt=inf"), {"time.dt", "inf", "is not finite"}},
      // ---- sizes that do not fit ----
      {"box_too_small_for_grains", v, {"--set", "box.lx=4.5", "--set", "grains.d_max=1.5"},
       {"box.lx", "4.5", "smaller than three neighbour cells", "allowed: >= 5.1"}},
      {"more_grains_than_ids", v, {"--set", "box.lx=10000", "--set", "box.ly=10000", "--set", "box.h=500"},
       {"box.h", "value 500", "grains", "grain ids are 32-bit", "allowed: box.h <="}},
      // ~1.07e9 grains: ids fit, memory (~430 GB at 400 bytes each) does not on any test machine.
      {"more_grains_than_memory", v, {"--set", "box.lx=5000", "--set", "box.ly=5000", "--set", "box.h=40"},
       {"box.h", "value 40", "GB of memory", "allowed: "}},
      {"base_pour_too_large", v,
       {"--set", "box.lx=10000", "--set", "box.ly=10000", "--set", "box.h=0", "--set", "base.pack_height=50", "--set",
        "base.depth=3"},
       {"base.pack_height", "value 50", "while pouring the base"}},
      {"time_step_unstable", "[contact]\nk_n = 5.6e3\n[time]\ndt = 0.5\n", {}, {"time.dt", "0.5", "exceeds the stability bound", "allowed: (0, "}},
      {"checkpoint_shorter_than_step", v, set("checkpoint.interval=1e-9"),
       {"checkpoint.interval", "1e-09", "shorter than one time step", "allowed: 0"}},
      // ---- contradictions ----
      {"dt_and_n_c", v, set("time.dt=0.001"), {"time.dt", "value 0.001 and time.n_c = 25", "both given", "allowed: one of the two"}},
      {"stage_and_protocol", "[[stage]]\nduration = 1\n[protocol]\nrelax_duration = 3\n", {},
       {"protocol.relax_duration", "[[stage]] blocks replace the default protocol"}},
      {"gamma_n_without_per_mass", v, set("contact.gamma_n=30"), {"contact.gamma_n", "per_mass", "\"restitution\""}},
      {"base_depth_above_packing", v, {"--set", "base.depth=6.5", "--set", "base.pack_height=7"},
       {"base.depth", "6.5", "below base.pack_height = 7"}},
      // ---- malformed input ----
      {"invalid_toml", "[box\nlx = 6\n", {}, {"not valid TOML", "line 1"}},
      {"set_without_equals", v, set("box.lx"), {"--set", "'box.lx' is not of the form key=value"}},
      {"set_missing_stage", v, set("stage[3].theta_deg=5"), {"stage[3].theta_deg", "no custom stage 3"}},
      {"name_escapes_folder", "name = \"../evil\"\n", {}, {"name", "\"../evil\"", "cannot name a run folder"}},
      // ---- missing files ----
      {"missing_initial_state", "initial_state = \"no-such-state.h5\"\n" + v, {},
       {"initial_state", "no-such-state.h5", "does not exist", "allowed: a ChuteLab state file"}},
      {"initial_state_is_a_folder", "initial_state = \"/tmp\"\n" + v, {}, {"initial_state", "/tmp", "is not a regular file"}},
  };
}

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ExitsWithCode2AndSaysWhatIsAllowed) {
  const BadCase& c = GetParam();
  const std::string dir = fresh_dir(std::string("bad-") + c.name);
  const std::string scene = dir + "/scene.toml", out_dir = dir + "/run";
  write_file(scene, c.scene);
  std::vector<std::string> args{"run", scene, "-o", out_dir, "-q", "-j1"};
  args.insert(args.end(), c.extra.begin(), c.extra.end());
  std::string out;
  const int rc = run_cli(args, &out, {}, 60);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("error: "), std::string::npos) << out;
  for (const auto& s : c.expect) EXPECT_NE(out.find(s), std::string::npos) << "missing '" << s << "' in: " << out;
  EXPECT_FALSE(fs::exists(out_dir)) << "a run folder was made for bad input";
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Table, BadInput, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });


// ---- the command line and the output folder ----

struct Cli {
  std::string dir, scene, out;
  Cli(const std::string& name) : dir(fresh_dir("cli-" + name)), scene(dir + "/scene.toml"), out(dir + "/run") {
    write_file(scene, valid());  // valid: only the command line or the output is wrong
  }
  ~Cli() { fs::remove_all(dir); }
  int run(std::vector<std::string> args, std::string* o, Limits lim = {}) {
    return run_cli(args, o, lim, 60);
  }
};

TEST(BadCommandLine, MissingSceneFile) {
  Cli c("missing");
  std::string out;
  EXPECT_EQ(c.run({"run", c.dir + "/nope.toml", "-o", c.out}, &out), 2);
  EXPECT_NE(out.find("scene file '" + c.dir + "/nope.toml' does not exist"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(c.out));
  EXPECT_EQ(c.run({"check", c.dir + "/nope.toml"}, &out), 2);
  EXPECT_NE(out.find("does not exist"), std::string::npos) << out;
}

TEST(BadCommandLine, ThreadsOutOfRangeAndResumeWithOut) {
  Cli c("threads");
  std::string out;
  EXPECT_EQ(c.run({"run", c.scene, "-o", c.out, "-j", "5000"}, &out), 2);
  EXPECT_NE(out.find("--threads"), std::string::npos) << out;
  EXPECT_EQ(c.run({"run", "--resume", c.out, "-o", c.out}, &out), 2);
  EXPECT_NE(out.find("excludes"), std::string::npos) << out;
  EXPECT_EQ(c.run({"run"}, &out), 2);
  EXPECT_NE(out.find("scene file is required"), std::string::npos) << out;
}

TEST(BadOutput, ExistingRunFolderIsNeverOverwrittenWithoutForce) {
  Cli c("exists");
  fs::create_directories(c.out);
  write_file(c.out + "/summary.json", "precious");
  std::string out;
  EXPECT_EQ(c.run({"run", c.scene, "-o", c.out, "-q"}, &out), 2);
  EXPECT_NE(out.find("already exists; use --force"), std::string::npos) << out;
  EXPECT_EQ(read_file(c.out + "/summary.json"), "precious");
  EXPECT_EQ(std::distance(fs::directory_iterator(c.out), fs::directory_iterator{}), 1);
}

TEST(BadOutput, FolderThatCannotBeCreated) {
  Cli c("uncreatable");
  write_file(c.dir + "/plain-file", "x");
  std::string out;
  // Root ignores permissions, so use paths no one can create: below a regular file, in /proc.
  for (const std::string& where : {c.dir + "/plain-file/run", std::string("/proc/chutelab-test-run")}) {
    EXPECT_EQ(c.run({"run", c.scene, "-o", where, "-q"}, &out), 2) << where;
    EXPECT_NE(out.find("cannot create run folder '" + where + "'"), std::string::npos) << out;
  }
  EXPECT_EQ(c.run({"run", c.scene, "-o", c.dir + "/plain-file", "-q"}, &out), 2);
  EXPECT_NE(out.find("exists and is not a folder"), std::string::npos) << out;
}

TEST(BadOutput, FullDiskIsFoundBeforeTheRun) {
  Cli c("full");
  std::string out;
  // A file-size limit makes every write past 16 KiB fail, as on a full disk.
  EXPECT_EQ(c.run({"run", c.scene, "-o", c.out, "-q"}, &out, Limits{16 * 1024}), 2);
  EXPECT_NE(out.find("is not writable (or the disk is full)"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(c.out + "/scene.toml"));
  // Not enough free space for the run's checkpoints (10^6 grains, 1000 checkpoints kept).
  EXPECT_EQ(c.run({"run", c.scene, "-o", c.out + "2", "-q", "--set", "box.lx=100", "--set", "box.ly=100", "--set",
                   "box.h=100", "--set", "checkpoint.keep=1000"},
                  &out),
            2);
  EXPECT_NE(out.find("MB free; the run needs about"), std::string::npos) << out;
}

}  // namespace
}  // namespace chute
