// A disk that fills up during a run (issue 18): the write that does not fit stops the run with
// a clear message and exit code 5, no temporary is left, the newest complete checkpoint stays
// and `run --resume` finishes the run once there is room. A real full disk: a small tmpfs
// (CI runs as root; elsewhere the test says why it is skipped).
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "run_util.hpp"

namespace chute {
namespace {

namespace fs = std::filesystem;
using namespace testing_util;

struct Tmpfs {
  std::string dir;
  bool mounted = false;
  explicit Tmpfs(const std::string& d, const char* size) : dir(d) {
    fs::create_directories(dir);
    mounted = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, (std::string("size=") + size).c_str()) == 0;
  }
  bool grow(const char* size) {
    return ::mount("tmpfs", dir.c_str(), "tmpfs", MS_REMOUNT, (std::string("size=") + size).c_str()) == 0;
  }
  ~Tmpfs() {
    if (mounted) ::umount2(dir.c_str(), MNT_DETACH);
    fs::remove_all(dir);
  }
};

TEST(FullDisk, StopsWithCode5KeepsTheNewestCheckpointAndResumes) {
  const std::string work = fresh_dir("full-disk");
  Tmpfs disk(work + "/disk", "1200k");
  if (!disk.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (needs root): " << std::strerror(errno);
  // ~250 grains: a state is ~90 kB; VTK frames every 0.05 time units fill 1.2 MB in a few units.
  write_file(work + "/s.toml", tiny_scene(1.0, 1.0, 20.0) +
                                   "[checkpoint]\ninterval = 0.5\nkeep = 2\n[output]\nvtk_interval = 0.05\n");
  const std::string run = disk.dir + "/run";
  std::string out;
  const int rc = run_cli({"run", work + "/s.toml", "-o", run, "-q", "-j1"}, &out, {}, 300);
  ASSERT_EQ(rc, 5) << out;
  EXPECT_NE(out.find("error: the disk is full: cannot write '" + run + "/"), std::string::npos) << out;
  EXPECT_NE(out.find("the newest complete checkpoint is " + run + "/checkpoints/ckpt-"), std::string::npos) << out;
  EXPECT_NE(out.find("continue with: chutelab run --resume " + run), std::string::npos) << out;
  for (auto& e : fs::recursive_directory_iterator(run))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << "temporary left: " << e.path();
  EXPECT_FALSE(fs::exists(run + "/final_state.h5"));
  // Room again: the run continues from its newest checkpoint and finishes.
  ASSERT_TRUE(disk.grow("64m"));
  ASSERT_EQ(run_cli({"run", "--resume", run, "-q", "-j1"}, &out, {}, 600), 0) << out;
  const auto sum = nlohmann::json::parse(read_file(run + "/summary.json"));
  EXPECT_FALSE(sum["interrupted"].get<bool>());
  EXPECT_EQ(sum["resumes"].get<int>(), 1);
  EXPECT_NEAR(sum["time"].get<double>(), 22.0, 0.01);
  EXPECT_TRUE(fs::exists(run + "/final_state.h5"));
}

}  // namespace
}  // namespace chute
