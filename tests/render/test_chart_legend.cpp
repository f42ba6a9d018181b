// Charts a reader can use (issue 18): legends where no data is, long titles wrapped, legends
// listing only what is drawn. The phase-diagram case: six runs, one (the flowing run at 23°,
// H = 20 d) in the top right corner, where VTK puts a legend.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "charts.hpp"

namespace chute {
namespace {

Figure phase_diagram(bool place) {
  Figure f;
  f.width = 800;
  f.height = 600;
  f.title = "phase diagram";
  f.place_legends = place;
  Panel p;
  p.x_title = "theta (deg)";
  p.y_title = "H / d";
  p.legend = true;
  auto curve = [](std::vector<double> x, std::vector<double> y, const char* label, Rgb colour, bool line, bool points) {
    Curve c;
    c.x = std::move(x), c.y = std::move(y), c.label = label, c.colour = colour, c.line = line, c.points = points;
    return c;
  };
  const Curve flowing = curve({21, 22, 23}, {20, 14, 20}, "flowing (steady)", {0, 114, 178}, false, true);
  const Curve arrested = curve({19, 20, 21}, {10, 14, 8}, "arrested", {213, 94, 0}, false, true);
  const Curve stop = curve({22}, {12}, "theta_stop(H) fit", {0, 0, 0}, true, false);  // one point: no line, no entry
  p.curves = {flowing, arrested, stop};
  f.panels = {p};
  return f;
}

TEST(ChartLegend, CoversNoPlottedPoint) {
  std::vector<int> covers;
  render_figure(phase_diagram(false), &covers);
  ASSERT_EQ(covers.size(), 1u);
  // VTK's own place, the top right, covers the run at 23°, H = 20 d: the measure sees it.
  EXPECT_GT(covers[0], 0);
  render_figure(phase_diagram(true), &covers);
  EXPECT_EQ(covers[0], 0) << "the legend's box overlaps a plotted point";
}

TEST(ChartLegend, DataInEveryCornerGetsHeadRoom) {
  Figure f = phase_diagram(true);
  Curve& c = f.panels[0].curves[0];
  c.x = {19, 19, 23, 23, 21};
  c.y = {8, 20, 8, 20, 14};
  std::vector<int> covers;
  render_figure(f, &covers);
  EXPECT_EQ(covers[0], 0);
}

TEST(ChartTitle, LongLinesAreWrappedAtSpaces) {
  const std::string t =
      "Six runs of the phase diagram at mu = 0.5 with the flowing and arrested verdicts and the fitted theta_stop(H) "
      "line from the bisection";
  const std::string w = wrap_title(t, 800, 20);
  EXPECT_GE(std::count(w.begin(), w.end(), '\n'), 1) << w;
  std::string joined = w;
  std::replace(joined.begin(), joined.end(), '\n', ' ');
  EXPECT_EQ(joined, t);  // nothing cut, only broken
  for (std::size_t a = 0, b; a < w.size(); a = b + 1) {
    b = w.find('\n', a);
    if (b == std::string::npos) b = w.size();
    EXPECT_LE(b - a, std::size_t(800 / (0.55 * 20))) << w;
  }
  EXPECT_EQ(wrap_title("short\ntwo lines", 800, 20), "short\ntwo lines");
}

}  // namespace
}  // namespace chute
