// Pictures of a constructed state: size, not blank, and the right colour where a sliding and
// a sticking grain project. Runs with DISPLAY unset (off-screen EGL).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include <vtkPointData.h>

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

TEST_F(RenderImage, CoordinationAndVelocityColours) {
  testing::SixGrains s;
  auto grid = grains_dataset(s.snapshot(), 10.0);
  RenderOptions o;
  o.width = 400;
  o.height = 300;
  o.color = ColorBy::Coordination;
  GrainRenderer r(o);
  RgbImage img = r.render(grid);
  auto at = [&](const GrainRenderer& rr, const RgbImage& im, int g) {
    const auto p = rr.project(s.grains.x[g].data());
    return im.at(int(std::lround(p[0])), int(std::lround(p[1])));
  };
  // The colour bar is fitted to the data: 0 … the most contacts of a flowing grain here.
  auto* z = grid->GetPointData()->GetArray("coordination");
  auto* fixed = grid->GetPointData()->GetArray("fixed");
  int top = 0;
  for (vtkIdType k = 0; k < grid->GetNumberOfPoints(); ++k)
    if (!fixed->GetTuple1(k)) top = std::max(top, int(z->GetTuple1(k)));
  ASSERT_EQ(top, 1);  // A, B, C, D have one contact each: the bar is 0 … 1, not 0 … 8
  EXPECT_LE(colour_distance(at(r, img, s.A), viridis(1.0)), 8);
  EXPECT_LE(colour_distance(at(r, img, s.E), viridis(0.0)), 8);
  EXPECT_LE(colour_distance(at(r, img, s.F), kColourBase), 8);

  o.color = ColorBy::Velocity;
  o.velocity_max = 2.0;
  GrainRenderer rv(o);
  img = rv.render(grid);
  // A moves at |v| = sqrt(1 + 0.01) of a 0..2 colour bar; the others rest.
  EXPECT_LE(colour_distance(at(rv, img, s.A), viridis(std::sqrt(1.01) / 2.0)), 8);
  EXPECT_LE(colour_distance(at(rv, img, s.C), viridis(0.0)), 8);
}

// A dense block: most grains are hidden. Sending only the visible ones must not change a
// single pixel, and must send fewer.
TEST_F(RenderImage, HiddenGrainTestDoesNotChangeThePicture) {
  testing::ConstructedState s;
  s.box.lx = 10;
  s.box.ly = 8;
  std::uint32_t seed = 12345;
  auto rnd = [&] { return (seed = seed * 1664525u + 1013904223u) / 4294967296.0; };
  for (int z = 0; z < 8; ++z)
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 10; ++x)
        s.add(x + 0.5 + 0.2 * (rnd() - 0.5), y + 0.5 + 0.2 * (rnd() - 0.5), 0.5 + z * 0.95, 0.45 + 0.1 * rnd(), z == 0);
  for (std::size_t k = 0; k + 1 < s.grains.size(); k += 3) s.touch(int(k), int(k + 1), k % 2 == 0, 1.0, 0.5);
  auto grid = grains_dataset(s.snapshot(), 7.0);
  RenderOptions o;
  o.width = 480;
  o.height = 360;
  o.tilt = false;  // the view from higher up, on which most of the block is hidden
  o.cull_hidden = false;
  GrainRenderer all(o);
  const RgbImage a = all.render(grid);
  o.cull_hidden = true;
  GrainRenderer culled(o);
  const RgbImage b = culled.render(grid);
  EXPECT_EQ(all.stats().drawn, s.grains.size());
  EXPECT_LT(culled.stats().drawn, s.grains.size() * 7 / 10);  // the hidden interior is not sent
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < a.rgb.size(); ++k) differ += a.rgb[k] != b.rgb[k];
  EXPECT_EQ(differ, 0u);
}

}  // namespace
}  // namespace chute

namespace chute {
namespace {

// A box full of grains, lx × ly × h: in a tiny one the grains fill the view.
testing::ConstructedState packed_box(double lx, double ly, double h) {
  testing::ConstructedState s;
  s.box.lx = lx;
  s.box.ly = ly;
  s.theta_deg = 27.5;
  for (double z = 0.5; z < h; z += 1.0)
    for (double y = 0.5; y < ly; y += 1.0)
      for (double x = 0.5; x < lx; x += 1.0) s.add(x, y, z, 0.5, z < 1.0);
  return s;
}

bool overlaps(const std::array<double, 4>& a, double x0, double y0, double x1, double y1) {
  return a[0] < x1 && x0 < a[2] && a[1] < y1 && y0 < a[3];
}
}  // namespace

// The arrows of gravity and flow go where no grain is: outside the projected box (and so off
// every grain's disc), inside the picture, clear of the legend; and they are drawn there.
TEST_F(RenderImage, ArrowsStayOffTheGrainsEvenInATinyBox) {
  const struct {
    double lx, ly, h;
    ColorBy color;
  } cases[] = {{3, 3, 4, ColorBy::Sliding}, {4, 4, 4, ColorBy::Velocity}, {6, 6, 4, ColorBy::Coordination},
               {20, 4, 3, ColorBy::Sliding}, {3, 3, 12, ColorBy::Sliding}};
  for (const auto& c : cases) {
    SCOPED_TRACE("box " + std::to_string(c.lx) + " x " + std::to_string(c.ly) + " x " + std::to_string(c.h));
    const testing::ConstructedState s = packed_box(c.lx, c.ly, c.h);
    RenderOptions o;
    o.width = 640;
    o.height = 480;
    o.color = c.color;
    GrainRenderer r(o);
    const RgbImage img = r.render(grains_dataset(s.snapshot(), c.h));
    const auto a = r.arrows_box(), g = r.grains_box();
    ASSERT_GT(a[2] - a[0], 20) << "no arrows drawn";
    EXPECT_GE(a[0], 0);
    EXPECT_GE(a[1], 0);
    EXPECT_LE(a[2], o.width);
    EXPECT_LE(a[3], o.height);
    EXPECT_FALSE(overlaps(a, g[0], g[1], g[2], g[3])) << "arrows inside the grains' box";
    const double rp = 0.5 * r.pixels_per_unit();
    for (std::size_t i = 0; i < s.grains.size(); ++i) {
      const auto p = r.project(s.grains.x[i].data());
      ASSERT_FALSE(overlaps(a, p[0] - rp, p[1] - rp, p[0] + rp, p[1] + rp)) << "grain " << i << " under the arrows";
      EXPECT_TRUE(p[0] - rp >= g[0] - 1 && p[0] + rp <= g[2] + 1 && p[1] - rp >= g[1] - 1 && p[1] + rp <= g[3] + 1)
          << "grain " << i << " outside the box the arrows avoid";
    }
    if (c.color == ColorBy::Sliding) {  // the legend's box: x from 75.5 %, y from 30 % to 50 % of the picture
      EXPECT_FALSE(overlaps(a, 0.755 * o.width, 0.30 * o.height, o.width, 0.50 * o.height)) << "arrows over the legend";
    }
    if (const char* keep = std::getenv("CHUTELAB_TEST_KEEP"))
      write_png(img, std::string(keep) + "/arrows_" + std::to_string(int(c.lx)) + "x" + std::to_string(int(c.h)) + ".png");
    // The flow arrow's colour is there, inside the arrows' box.
    std::size_t flow_px = 0;
    for (int y = int(a[1]); y < int(a[3]); ++y)
      for (int x = int(a[0]); x < int(a[2]); ++x) flow_px += colour_distance(img.at(x, y), kColourSticking) < 10;
    EXPECT_GT(flow_px, 100u);
  }
}

}  // namespace chute
