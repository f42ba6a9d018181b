// The real binary, killed and resumed: a run killed with SIGKILL at a random moment (after its
// first checkpoint) and resumed ends with a final state bit-identical to an uninterrupted run
// with the same thread count; SIGINT / SIGTERM checkpoint and say how to resume; a damaged,
// foreign or other-version checkpoint is refused and nothing in the run folder changes.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>

#include <nlohmann/json.hpp>

#include "io/checkpoint.hpp"
#include "io/file_seal.hpp"
#include "run_util.hpp"

namespace chute {
namespace {

namespace fs = std::filesystem;
using namespace testing_util;

// 6 time units (~5,000 steps), a checkpoint every half time unit. The SIGKILL test runs on two
// threads (the force buffers of several threads are part of what must continue exactly), the
// others on one.
class Resume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root = fresh_dir("resume");
    scene = root + "/scene.toml";  // the name (and so the resolved scene) of the shared runs
    const std::string text = tiny_scene() + "[checkpoint]\ninterval = 0.5\nkeep = 3\n";
    write_file(scene, text);
    std::string out;
    ref = shared_run("resume-ref-j1", text, {"-j1", "-q"}, &out);  // the uninterrupted run
    ref_rc = ref.empty() ? 1 : 0;
    ref_out = out;
    if (ref_rc == 0) ref_wall = summary(ref)["wall_s"].get<double>();  // the stepping, not the base pour
    ref_j1 = ref;
    wall_j1 = ref_wall;
  }
  static void use_two_threads() {
    std::string out;
    ref = shared_run("resume-ref-j2", read_file(scene), {"-j2", "-q"}, &out);
    ASSERT_FALSE(ref.empty()) << out;
    ref_wall = summary(ref)["wall_s"].get<double>();
    threads = "-j2";
  }
  static void TearDownTestSuite() { fs::remove_all(root); }
  void SetUp() override { ASSERT_EQ(ref_rc, 0) << ref_out; }
  void TearDown() override {  // back to the one-thread reference
    ref = ref_j1;
    ref_wall = wall_j1;
    threads = "-j1";
  }

  static nlohmann::json summary(const std::string& dir) {
    return nlohmann::json::parse(read_file(dir + "/summary.json"));
  }
  // The final state, every other output file and everything in summary.json but wall-clock
  // facts are those of the uninterrupted run (observers' results included: their accumulators
  // came back from the checkpoint).
  static void expect_same_as_reference(const std::string& dir) {
    ASSERT_TRUE(fs::exists(dir + "/final_state.h5"));
    EXPECT_GT(h5_dataset_count(ref + "/final_state.h5"), 15u);
    std::size_t files = 0;
    for (auto& e : fs::recursive_directory_iterator(ref)) {
      const std::string rel = fs::relative(e.path(), ref).string();
      if (!e.is_regular_file() || rel == "summary.json" || rel.rfind("checkpoints", 0) == 0) continue;
      ++files;
      const std::string mine = dir + "/" + rel;
      ASSERT_TRUE(fs::exists(mine)) << rel << " missing after the resume";
      if (e.path().extension() == ".h5") EXPECT_EQ(h5_differences(e.path().string(), mine), "") << rel;
      else EXPECT_TRUE(read_file(e.path().string()) == read_file(mine)) << rel << " differs";
    }
    EXPECT_GE(files, 2u);  // final_state.h5 and scene.toml at least
    auto a = summary(ref), b = summary(dir);
    EXPECT_GE(b["resumes"].get<int>(), 1);
    // The run's cost counts every process: the one stopped had stepped before its checkpoint.
    EXPECT_GT(b["cpu_s"].get<double>(), b["cpu_s_this_process"].get<double>());
    EXPECT_GT(b["wall_s"].get<double>(), b["wall_s_this_process"].get<double>());
    EXPECT_EQ(a["cpu_s"].get<double>(), a["cpu_s_this_process"].get<double>());  // never resumed
    for (const char* k : {"wall_s", "cpu_s", "wall_s_this_process", "cpu_s_this_process", "particle_steps_per_s",
                          "memory_bytes_per_grain", "resumes", "base_source", "base_build_s"}) {
      a.erase(k);
      b.erase(k);
    }
    EXPECT_EQ(a, b) << "summary.json differs:\n" << nlohmann::json::diff(a, b).dump(1);
  }
  // A run of the reference scene in its own folder, stopped by sig once it has written its
  // first checkpoint (plus delay_s). Returns the exit code; killed_early when it finished first.
  static int run_and_stop(const std::string& dir, int sig, double delay_s, bool* finished_first,
                          std::string* out) {
    Child c({"run", scene, "-o", dir, threads, "-q"}, dir + ".log");
    const bool ck = wait_for([&] { return !list_checkpoints(dir + "/checkpoints").empty() || !c.running(); }, 120);
    EXPECT_TRUE(ck);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
    *finished_first = !c.running();
    if (!*finished_first) c.signal(sig);
    const int rc = c.wait();
    *out = c.output();
    return rc;
  }

  static inline std::string root, scene, ref, ref_out;
  static inline std::string threads = "-j1", ref_j1;
  static inline double wall_j1 = 0;
  static inline int ref_rc = -1;
  static inline double ref_wall = 0;
};

TEST_F(Resume, SigkillAtARandomMomentThenResumeIsBitIdentical) {
  use_two_threads();
  const unsigned seed = std::random_device{}();
  std::mt19937 rng(seed);
  bool killed = false;
  std::string dir, out;
  for (int attempt = 0; attempt < 4 && !killed; ++attempt) {
    // Uniform over most of the run (the first checkpoint is ~8 % in).
    const double delay = std::uniform_real_distribution<double>(0.0, 0.85 * ref_wall / (1 + attempt))(rng);
    dir = root + "/kill" + std::to_string(attempt);
    std::printf("kill seed %u: SIGKILL %.3f s after the first checkpoint (reference run: %.2f s)\n", seed, delay,
                ref_wall);
    bool finished = false;
    const int rc = run_and_stop(dir, SIGKILL, delay, &finished, &out);
    // Ended before the kill, or killed after its results were complete (while drawing its
    // plots, the last thing a run does): try an earlier moment.
    if (finished || fs::exists(dir + "/final_state.h5")) continue;
    EXPECT_EQ(rc, 128 + SIGKILL) << out;
    killed = true;
  }
  ASSERT_TRUE(killed) << "the run always finished before it could be killed";
  ASSERT_FALSE(fs::exists(dir + "/final_state.h5"));
  const auto ck = list_checkpoints(dir + "/checkpoints");
  ASSERT_FALSE(ck.empty());
  std::printf("resuming from %s\n", fs::path(ck.front()).filename().c_str());
  EXPECT_EQ(run_cli({"run", "--resume", dir, "-q"}, &out), 0) << out;
  expect_same_as_reference(dir);
}

TEST_F(Resume, SigintFinishesTheStepCheckpointsAndSaysHowToResume) {
  for (int sig : {SIGINT, SIGTERM}) {
    const std::string dir = root + "/sig" + std::to_string(sig);
    bool finished = false;
    std::string out;
    const int rc = run_and_stop(dir, sig, 0.1 * ref_wall, &finished, &out);
    ASSERT_FALSE(finished) << "the run ended before the signal";
    EXPECT_EQ(rc, 3) << out;
    EXPECT_NE(out.find("chutelab run --resume " + dir), std::string::npos) << out;
    const auto s = summary(dir);
    EXPECT_TRUE(s["interrupted"].get<bool>());
    EXPECT_FALSE(fs::exists(dir + "/final_state.h5"));
    // The checkpoint is of the step the run stopped at.
    const auto ck = list_checkpoints(dir + "/checkpoints");
    ASSERT_FALSE(ck.empty());
    EXPECT_EQ(fs::path(ck.front()).filename().string(), checkpoint_file_name(s["steps"].get<std::int64_t>()));
    EXPECT_EQ(run_cli({"run", "--resume", dir, "-q"}, &out), 0) << out;
    expect_same_as_reference(dir);
  }
}

// ---- refusals: each leaves the run folder exactly as it was ----

std::map<std::string, std::string> folder_contents(const std::string& dir) {
  std::map<std::string, std::string> m;
  for (auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) m[fs::relative(e.path(), dir).string()] = read_file(e.path().string());
  return m;
}

class ResumeRefusal : public Resume {
 protected:
  // A copy of the reference folder that looks killed: no final state, no summary.
  void SetUp() override {
    Resume::SetUp();
    dir = root + "/" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir);
    fs::copy(ref, dir, fs::copy_options::recursive);
    fs::remove(dir + "/final_state.h5");
    fs::remove(dir + "/summary.json");
    newest = list_checkpoints(dir + "/checkpoints").at(0);
  }
  // Resumes, expecting exit code 2 with a message containing what, and no change in dir.
  void expect_refused(const std::string& what, const std::vector<std::string>& extra = {}) {
    const auto before = folder_contents(dir);
    std::vector<std::string> args{"run", "--resume", dir, "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::string out;
    EXPECT_EQ(run_cli(args, &out), 2) << out;
    EXPECT_NE(out.find(what), std::string::npos) << out;
    EXPECT_NE(out.find("error: "), std::string::npos) << out;
    EXPECT_TRUE(folder_contents(dir) == before) << "the run folder changed";
  }
  std::string dir, newest;
};

TEST_F(ResumeRefusal, IntactCopyResumes) {  // the control: the damage below is what is refused
  std::string out;
  EXPECT_EQ(run_cli({"run", "--resume", dir, "-q"}, &out), 0) << out;
  expect_same_as_reference(dir);
}

TEST_F(ResumeRefusal, Truncated) {
  fs::resize_file(newest, fs::file_size(newest) / 2);
  expect_refused("is truncated or incomplete");
  expect_refused("to resume from the older checkpoint");  // names the way out
}

TEST_F(ResumeRefusal, Corrupt) {
  std::string b = read_file(newest);
  b[b.size() / 3] ^= 0x10;
  write_file(newest, b);
  expect_refused("is corrupt (checksum mismatch)");
}

TEST_F(ResumeRefusal, OtherFormatVersion) {
  unseal_file(newest);
  hid_t f = H5Fopen(newest.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  hid_t g = H5Gopen2(f, "/checkpoint", H5P_DEFAULT);
  H5Adelete(g, "format_version");
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(g, "format_version", H5T_NATIVE_INT64, sp, H5P_DEFAULT, H5P_DEFAULT);
  const std::int64_t v = 7;
  H5Awrite(a, H5T_NATIVE_INT64, &v);
  H5Aclose(a);
  H5Sclose(sp);
  H5Gclose(g);
  H5Fclose(f);
  seal_file(newest);
  expect_refused("checkpoint format version 7");
}

TEST_F(ResumeRefusal, DifferentSceneInRunFolder) {
  std::string s = read_file(dir + "/scene.toml");
  const auto at = s.find("k_n = 5600");
  ASSERT_NE(at, std::string::npos) << s;
  s.replace(at, 10, "k_n = 5700");
  write_file(dir + "/scene.toml", s);
  expect_refused("written for a different scene");
}

TEST_F(ResumeRefusal, DifferentSceneOnCommandLine) {
  const std::string other = dir + ".other.toml";
  write_file(other, tiny_scene(2.0, 2.0, 2.5) + "[checkpoint]\ninterval = 0.5\nkeep = 3\n");
  expect_refused("different scene than the one given", {other});
  expect_refused("--set cannot change", {"--set", "contact.mu=0.3"});
}

TEST_F(ResumeRefusal, CheckpointOfAnotherRun) {
  // A checkpoint from another scene's run, copied in as the newest.
  const std::string other_dir = root + "/other-run", other = root + "/other.toml";
  if (!fs::exists(other_dir + "/checkpoints")) {
    std::string text = tiny_scene(0.5, 0.5, 0.5) + "[checkpoint]\ninterval = 0.5\n";
    text.replace(text.find("k_n = 5.6e3"), 11, "k_n = 5.6e3\nmu = 0.4");  // same base, other physics
    write_file(other, text);
    ASSERT_EQ(run_cli({"run", other, "-o", other_dir, "-j1", "-q"}), 0);
  }
  const auto theirs = list_checkpoints(other_dir + "/checkpoints").at(0);
  fs::copy_file(theirs, dir + "/checkpoints/" + checkpoint_file_name(999999999));
  expect_refused("written for a different scene");
}

TEST_F(ResumeRefusal, NoCheckpointNoFolderFinishedRun) {
  for (auto& f : list_checkpoints(dir + "/checkpoints")) fs::remove(f);
  expect_refused("has no checkpoint to resume from");
  std::string out;
  EXPECT_EQ(run_cli({"run", "--resume", root + "/does-not-exist", "-q"}, &out), 2);
  EXPECT_NE(out.find("does not exist"), std::string::npos) << out;
  EXPECT_EQ(run_cli({"run", "--resume", ref, "-q"}, &out), 2);  // finished: nothing to do
  EXPECT_NE(out.find("has finished"), std::string::npos) << out;
  EXPECT_EQ(run_cli({"run", "--resume", dir, "--force", "-q"}, &out), 2);
  EXPECT_NE(out.find("contradicts"), std::string::npos) << out;
}

TEST_F(ResumeRefusal, ForceStartsAnewWithoutTheOldCheckpoints) {
  // --force overwrites a run folder: the old run's checkpoints must not outlive it, or a later
  // --resume would continue the old run.
  const auto old = list_checkpoints(dir + "/checkpoints");
  ASSERT_FALSE(old.empty());
  std::string out;
  EXPECT_EQ(run_cli({"run", scene, "-o", dir, "--force", "-q", "-j1", "--set", "checkpoint.interval=0"}, &out), 0)
      << out;
  EXPECT_TRUE(list_checkpoints(dir + "/checkpoints").empty());
  EXPECT_EQ(h5_differences(ref + "/final_state.h5", dir + "/final_state.h5", {"scene"}), "");
}

}  // namespace
}  // namespace chute
