// Movies: frames piped to ffmpeg become an MP4 whose frame count ffprobe confirms; nothing
// else is left on disk, and an abandoned movie leaves nothing at all.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "grain_dataset.hpp"
#include "grain_renderer.hpp"
#include "movie_encoder.hpp"
#include "render_fixture.hpp"

namespace chute {
namespace {

namespace fs = std::filesystem;

int ffprobe_frames(const fs::path& movie) {
  const std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
                          "-of csv=p=0 '" + movie.string() + "'";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  int n = -1;
  if (std::fscanf(p, "%d", &n) != 1) n = -1;
  ::pclose(p);
  return n;
}

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("chutelab_movie_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(RenderMovie, ThreeFramesMakeAThreeFrameMovie) {
  unsetenv("DISPLAY");
  const fs::path dir = fresh("three");
  testing::SixGrains s;
  RenderOptions o;
  o.width = 161;  // odd sizes are padded for yuv420p
  o.height = 121;
  GrainRenderer r(o);
  {
    MovieEncoder m((dir / "run.mp4").string(), o.width, o.height, 5.0);
    for (int k = 0; k < 3; ++k) {
      s.grains.x[s.E].x() -= 1.0;  // something moves
      s.time += 1.0;
      m.add(r.render(grains_dataset(s.snapshot(), 10.0)));
    }
    m.finish();
    EXPECT_EQ(m.frames(), 3);
  }
  EXPECT_EQ(ffprobe_frames(dir / "run.mp4"), 3);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().filename(), "run.mp4");
  }
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

TEST(RenderMovie, AbandonedMovieLeavesNothing) {
  const fs::path dir = fresh("abandoned");
  {
    MovieEncoder m((dir / "never.mp4").string(), 32, 32, 10.0);
    RgbImage f;
    f.width = f.height = 32;
    f.rgb.assign(32 * 32 * 3, 128);
    m.add(f);
    RgbImage wrong;
    wrong.width = 16;
    wrong.height = 32;
    wrong.rgb.assign(16 * 32 * 3, 0);
    EXPECT_THROW(m.add(wrong), std::runtime_error);
  }  // destroyed without finish()
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace chute
