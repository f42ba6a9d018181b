// Pictures of a constructed state: size, not blank, and the right colour where a sliding and
// a sticking grain project. Runs with DISPLAY unset (off-screen EGL).
#include <gtest/gtest.h>

#include <cstdlib>

#include "grain_dataset.hpp"
#include "grain_renderer.hpp"
#include "render_fixture.hpp"
#include "style.hpp"

namespace chute {
namespace {

int colour_distance(const std::uint8_t* px, const Rgb& c) {
  int d = 0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(px[k]) - int(c[k])));
  return d;
}

class RenderImage : public ::testing::Test {
 protected:
  void SetUp() override { unsetenv("DISPLAY"); }
};

TEST_F(RenderImage, SlidingColoursAtProjectedGrains) {
  testing::SixGrains s;
  auto grid = grains_dataset(s.snapshot(), 10.0);
  RenderOptions o;
  o.width = 400;
  o.height = 300;
  GrainRenderer r(o);
  const RgbImage img = r.render(grid);
  ASSERT_EQ(img.width, 400);
  ASSERT_EQ(img.height, 300);
  if (const char* keep = std::getenv("CHUTELAB_TEST_KEEP")) write_png(img, std::string(keep) + "/six_sliding.png");

  std::size_t ink = 0;
  for (std::size_t k = 0; k < img.rgb.size(); k += 3)
    ink += colour_distance(&img.rgb[k], kColourBackground) > 30;
  EXPECT_GT(ink, img.rgb.size() / 3 / 100) << "picture is (nearly) blank";

  auto at = [&](int g) {
    const auto p = r.project(s.grains.x[g].data());
    const int x = int(std::lround(p[0])), y = int(std::lround(p[1]));
    EXPECT_TRUE(x >= 0 && x < img.width && y >= 0 && y < img.height) << "grain " << g << " off the picture";
    return img.at(std::clamp(x, 0, img.width - 1), std::clamp(y, 0, img.height - 1));
  };
  EXPECT_LE(colour_distance(at(s.A), kColourSliding), 8);
  EXPECT_LE(colour_distance(at(s.B), kColourSliding), 8);
  EXPECT_LE(colour_distance(at(s.C), kColourSticking), 8);
  EXPECT_LE(colour_distance(at(s.D), kColourSticking), 8);
  EXPECT_LE(colour_distance(at(s.E), kColourNoContact), 8);
  EXPECT_LE(colour_distance(at(s.F), kColourBase), 8);
}

}  // namespace
}  // namespace chute
