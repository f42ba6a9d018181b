// The render command end to end on a tiny run: a picture of the last frame from the run
// folder's vtk/ series, a movie of all frames, snapshots during the run, and clear refusals
// (exit code 2) for a frame that does not exist or a folder without frames.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "image.hpp"
#include "style.hpp"
#include "vtk_series.hpp"

namespace chute {
namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string cmd = "env -u DISPLAY " + std::string(test_paths::binary) + " " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class RenderCommand : public ::testing::Test {
 protected:
  static fs::path dir;
  static void SetUpTestSuite() {
    dir = fs::temp_directory_path() / ("chutelab_render_cmd_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "tiny.toml")
        << "seed = 5\n[box]\nlx = 6.0\nly = 6.0\nh = 3.0\n[contact]\nk_n = 5.6e3\n[time]\nn_c = 20\n"
           "[base]\npack_height = 5.0\ndepth = 2.0\ncache_dir = \"" << (dir / "cache").string()
        << "\"\n[flow]\ntheta_deg = 26.0\n[protocol]\nerase_duration = 1.0\nrelax_duration = 1.0\n"
           "measure_duration = 1.0\n[output]\nvtk_interval = 0.7\nsnapshot_interval = 1.4\n"
           "snapshot_width = 200\nsnapshot_height = 150\nsnapshot_color = \"coordination\"\n";
    ASSERT_EQ(run("run " + (dir / "tiny.toml").string() + " -q -j 1 --out " + (dir / "run").string()), 0);
  }
  static void TearDownTestSuite() { fs::remove_all(dir); }
};
fs::path RenderCommand::dir;

TEST_F(RenderCommand, PictureOfTheLastFrame) {
  const auto frames = read_series((dir / "run").string());
  ASSERT_GE(frames.size(), 3u);
  const fs::path out = dir / "last.png";
  ASSERT_EQ(run("render " + (dir / "run").string() + " --last --width 320 --height 240 --out " + out.string()), 0);
  const RgbImage img = read_png(out.string());
  EXPECT_EQ(img.width, 320);
  EXPECT_EQ(img.height, 240);
  std::size_t ink = 0;
  for (std::size_t k = 0; k < img.rgb.size(); k += 3) ink += img.rgb[k] < 200 || img.rgb[k + 2] < 200;
  EXPECT_GT(ink, 2000u);
  // Default name: <run folder>_<color>_frame_NNNNNN.png of the frame asked for, in the current
  // folder (the run folder is input: never written unless named).
  const std::string in_dir = "cd " + dir.string() + " && ";
  ASSERT_EQ(std::system((in_dir + "env -u DISPLAY " + test_paths::binary + " render run --frame 1 --color velocity "
                         "--width 64 --height 48 > /dev/null 2>&1").c_str()),
            0);
  EXPECT_TRUE(fs::exists(dir / "run_velocity_frame_000001.png"));
  EXPECT_FALSE(fs::exists(dir / "run/images/velocity_frame_000001.png"));
}

TEST_F(RenderCommand, MovieHasOneFramePerOutput) {
  const auto frames = read_series((dir / "run").string());
  const fs::path movie = dir / "run.mp4";
  ASSERT_EQ(run("render " + (dir / "run").string() + " --movie " + movie.string() + " --fps 4 --width 160 --height 120"), 0);
  FILE* p = ::popen(("ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 " +
                     movie.string()).c_str(), "r");
  int n = -1;
  ASSERT_EQ(std::fscanf(p, "%d", &n), 1);
  ::pclose(p);
  EXPECT_EQ(n, int(frames.size()));
}

TEST_F(RenderCommand, SnapshotsDuringTheRun) {
  nlohmann::json sum;
  std::ifstream(dir / "run/summary.json") >> sum;
  const int n = sum["snapshots"]["images"];
  EXPECT_EQ(n, int(sum["steps"].get<std::int64_t>() / sum["snapshots"]["interval_steps"].get<std::int64_t>()));
  ASSERT_GE(n, 1);
  const RgbImage img = read_png((dir / "run/images/coordination_000000.png").string());
  EXPECT_EQ(img.width, 200);
  EXPECT_EQ(img.height, 150);
}

TEST_F(RenderCommand, RefusesWhatIsNotThere) {
  EXPECT_EQ(run("render " + (dir / "run").string() + " --frame 999"), 2);
  fs::create_directories(dir / "empty");
  EXPECT_EQ(run("render " + (dir / "empty").string()), 2);
  EXPECT_EQ(run("render " + (dir / "nowhere").string()), 2);
  EXPECT_EQ(run("render " + (dir / "run").string() + " --color rainbow"), 2);
  EXPECT_EQ(run("run " + (dir / "tiny.toml").string() + " -q --out " + (dir / "bad").string() +
                " --set output.snapshot_color=rainbow"), 2);
}

}  // namespace
}  // namespace chute
