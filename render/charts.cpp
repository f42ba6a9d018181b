#include "charts.hpp"

#include <algorithm>
#include <cmath>

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartMatrix.h>
#include <vtkChartXY.h>
#include <vtkContext2D.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkBrush.h>
#include <vtkPlot.h>
#include <vtkPlotArea.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkVector.h>
#include <vtkWeakPointer.h>

#include "offscreen_gl.hpp"

namespace chute {

namespace {

vtkSmartPointer<vtkTable> table_of(const std::vector<std::pair<const char*, std::vector<double>>>& cols) {
  auto t = vtkSmartPointer<vtkTable>::New();
  for (const auto& [name, v] : cols) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(vtkIdType(v.size()));
    for (std::size_t k = 0; k < v.size(); ++k) a->SetValue(vtkIdType(k), v[k]);
    t->AddColumn(a);
  }
  return t;
}

bool finite_point(const Curve& c, std::size_t k) {
  return k < c.y.size() && std::isfinite(c.x[k]) && std::isfinite(c.y[k]);
}

// Markers sized for reading on a projector: about the height of a capital letter.
float marker_px(const Curve& c, int fs) { return c.marker > 0 ? c.marker : std::max(9.0f, fs * 0.9f); }

// Whether the curve draws anything inside the panel's axis ranges (a legend lists only what is
// drawn: a line of one point, or one whose points all fall outside the axes, is left out).
bool draws_inside(const Curve& c, double x0, double x1, double y0, double y1) {
  int inside = 0;
  for (std::size_t k = 0; k < c.x.size(); ++k)
    if (finite_point(c, k) && c.x[k] >= x0 && c.x[k] <= x1 && c.y[k] >= y0 && c.y[k] <= y1) ++inside;
  return c.points ? inside > 0 : inside > 1;
}

void style_axis(vtkAxis* a, const std::string& title, int fs) {
  a->SetTitle(title);
  style_text(a->GetTitleProperties(), fs + 2);
  style_text(a->GetLabelProperties(), fs);
  a->GetTitleProperties()->SetBold(false);
  a->GetGridPen()->SetColor(225, 225, 225);
}

// y range of a panel's data, for spans that should cover it.
void y_range(const Panel& p, double& lo, double& hi) {
  lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto& c : p.curves)
    for (std::size_t k = 0; k < c.x.size(); ++k) {
      if (!finite_point(c, k)) continue;
      lo = std::min(lo, c.y[k]), hi = std::max(hi, c.y[k]);
      if (k < c.lo.size() && std::isfinite(c.lo[k])) lo = std::min(lo, c.lo[k]);
      if (k < c.hi.size() && std::isfinite(c.hi[k])) hi = std::max(hi, c.hi[k]);
    }
  if (!(lo <= hi)) lo = 0, hi = 1;
  if (hi - lo < 1e-12) lo -= 0.5, hi += 0.5;
}

void fill_chart(vtkChartXY* chart, const Panel& p, int fs) {
  style_axis(chart->GetAxis(vtkAxis::BOTTOM), p.x_title, fs);
  style_axis(chart->GetAxis(vtkAxis::LEFT), p.y_title, fs);
  if (!p.x_ticks.empty()) {
    vtkNew<vtkDoubleArray> ticks;
    for (double x : p.x_ticks) ticks->InsertNextValue(x);
    chart->GetAxis(vtkAxis::BOTTOM)->SetCustomTickPositions(ticks);
  }
  bool any = false;
  for (const auto& c : p.curves)
    for (std::size_t k = 0; k < c.x.size(); ++k) any = any || finite_point(c, k);
  if (!any) {
    chart->SetTitle(p.empty_note.empty() ? "(no data)" : p.empty_note);
    style_text(chart->GetTitleProperties(), fs);
    return;
  }
  double ylo, yhi;
  y_range(p, ylo, yhi);
  const double pad = 0.03 * (yhi - ylo);
  for (const auto& s : p.spans) {
    const double xm = 0.5 * (s.x0 + s.x1);  // vtkPlotArea draws nothing for only two points
    auto t = table_of({{"x", {s.x0, xm, s.x1}}, {"lo", {ylo - pad, ylo - pad, ylo - pad}}, {"hi", {yhi + pad, yhi + pad, yhi + pad}}});
    auto* area = vtkPlotArea::SafeDownCast(chart->AddPlot(vtkChart::AREA));
    area->SetInputData(t);
    area->SetInputArray(0, "x");
    area->SetInputArray(1, "lo");
    area->SetInputArray(2, "hi");
    area->SetColor(160, 160, 160, 90);
    area->SetLabel(s.label);
    area->SetLegendVisibility(!s.label.empty());
  }
  for (const auto& c : p.curves) {
    std::vector<double> x, y, lo, hi;
    for (std::size_t k = 0; k < c.x.size(); ++k)
      if (finite_point(c, k)) {
        x.push_back(c.x[k]);
        y.push_back(c.y[k]);
        const bool band = k < c.lo.size() && k < c.hi.size() && std::isfinite(c.lo[k]) && std::isfinite(c.hi[k]);
        lo.push_back(band ? c.lo[k] : c.y[k]);
        hi.push_back(band ? c.hi[k] : c.y[k]);
      }
    if (x.empty()) continue;
    auto t = table_of({{"x", x}, {"y", y}, {"lo", lo}, {"hi", hi}});
    if (!c.lo.empty() && !c.hi.empty()) {
      auto* band = vtkPlotArea::SafeDownCast(chart->AddPlot(vtkChart::AREA));
      band->SetInputData(t);
      band->SetInputArray(0, "x");
      band->SetInputArray(1, "lo");
      band->SetInputArray(2, "hi");
      band->SetColor(c.colour[0], c.colour[1], c.colour[2], 60);
      band->SetLegendVisibility(false);
    }
    if (c.line && x.size() >= 2) {  // one point makes no line (and no legend entry)
      vtkPlot* line = chart->AddPlot(vtkChart::LINE);
      line->SetInputData(t, "x", "y");
      line->SetColor(c.colour[0], c.colour[1], c.colour[2], 255);
      line->SetWidth(c.width);
      line->SetLabel(c.label);
      line->SetLegendVisibility(!c.label.empty() && !c.points);
    }
    if (c.points) {
      auto* pts = vtkPlotPoints::SafeDownCast(chart->AddPlot(vtkChart::POINTS));
      pts->SetInputData(t, "x", "y");
      pts->SetColor(c.colour[0], c.colour[1], c.colour[2], 255);
      pts->SetMarkerStyle(vtkPlotPoints::CIRCLE);
      pts->SetMarkerSize(marker_px(c, fs));
      pts->SetLabel(c.label);
      pts->SetLegendVisibility(!c.label.empty());
      if (c.hollow) {  // a white disc inside the marker: a ring (VTK's markers are filled)
        auto* inner = vtkPlotPoints::SafeDownCast(chart->AddPlot(vtkChart::POINTS));
        inner->SetInputData(t, "x", "y");
        inner->SetColor(255, 255, 255, 255);
        inner->SetMarkerStyle(vtkPlotPoints::CIRCLE);
        inner->SetMarkerSize(0.55f * marker_px(c, fs));
        inner->SetLegendVisibility(false);
      }
    }
  }
  // Axes padded beyond the extreme data, so no point sits on the frame (markers would be cut
  // in half); a bounded quantity keeps to its bounds.
  bool markers = false;
  double xlo = HUGE_VAL, xhi = -HUGE_VAL;
  for (const auto& c : p.curves) {
    markers = markers || c.points;
    for (std::size_t k = 0; k < c.x.size(); ++k)
      if (finite_point(c, k)) xlo = std::min(xlo, c.x[k]), xhi = std::max(xhi, c.x[k]);
  }
  if (!(xlo < xhi)) xlo -= 0.5, xhi += 0.5;
  vtkAxis* ya = chart->GetAxis(vtkAxis::LEFT);
  const double my = 0.06 * (yhi - ylo);
  double y0 = ylo - my, y1 = yhi + my;
  if (std::isfinite(p.y_floor)) y0 = std::max(y0, p.y_floor);
  if (std::isfinite(p.y_ceiling)) y1 = std::min(y1, p.y_ceiling);
  ya->SetBehavior(vtkAxis::FIXED);
  ya->SetRange(y0, y1);
  double x0 = xlo, x1 = xhi;
  if (markers) {
    const double m = 0.05 * (xhi - xlo);
    x0 = xlo - m, x1 = xhi + m;
    vtkAxis* xa = chart->GetAxis(vtkAxis::BOTTOM);
    xa->SetBehavior(vtkAxis::FIXED);
    xa->SetRange(x0, x1);
  }
  // The legend lists what is drawn: entries of curves with nothing inside the axes go.
  for (const auto& c : p.curves)
    if (!c.label.empty() && !draws_inside(c, x0, x1, y0, y1))
      for (vtkIdType i = 0; i < chart->GetNumberOfPlots(); ++i)
        if (chart->GetPlot(i)->GetLabel() == c.label) chart->GetPlot(i)->SetLegendVisibility(false);
  if (p.legend) {
    chart->SetShowLegend(true);
    vtkChartLegend* l = chart->GetLegend();
    l->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    l->SetVerticalAlignment(vtkChartLegend::TOP);
    l->GetBrush()->SetColor(255, 255, 255, 235);
    style_text(l->GetLabelProperties(), fs);
  }
}

// ---- legends where no data is ----
struct LegendRect {
  double x0, y0, x1, y1;  // scene pixels
};

// The legend's box as drawn at the last render (VTK 9.1 returns it in scene pixels).
LegendRect legend_box(vtkChartXY* chart, vtkContext2D* painter) {
  vtkChartLegend* l = chart->GetLegend();
  const vtkRectf r = l->GetBoundingRect(painter);
  return {r.GetX(), r.GetY(), r.GetX() + r.GetWidth(), r.GetY() + r.GetHeight()};
}

// Points of the panel whose markers (or line vertices) touch the box.
int points_under(vtkChartXY* chart, const Panel& p, const LegendRect& b, int fs) {
  vtkAxis* xa = chart->GetAxis(vtkAxis::BOTTOM);
  vtkAxis* ya = chart->GetAxis(vtkAxis::LEFT);
  const float* xp1 = xa->GetPoint1();
  const float* xp2 = xa->GetPoint2();
  const float* yp1 = ya->GetPoint1();
  const float* yp2 = ya->GetPoint2();
  const double xmin = xa->GetMinimum(), xmax = xa->GetMaximum(), ymin = ya->GetMinimum(), ymax = ya->GetMaximum();
  int n = 0;
  for (const auto& c : p.curves) {
    const double r = c.points ? 0.5 * marker_px(c, fs) : 1.0;
    for (std::size_t k = 0; k < c.x.size(); ++k) {
      if (!finite_point(c, k) || c.x[k] < xmin || c.x[k] > xmax || c.y[k] < ymin || c.y[k] > ymax) continue;
      const double X = xp1[0] + (c.x[k] - xmin) / (xmax - xmin) * (xp2[0] - xp1[0]);
      const double Y = yp1[1] + (c.y[k] - ymin) / (ymax - ymin) * (yp2[1] - yp1[1]);
      if (X + r >= b.x0 && X - r <= b.x1 && Y + r >= b.y0 && Y - r <= b.y1) ++n;
    }
  }
  return n;
}

void align_legend(vtkChartXY* chart, int corner) {
  vtkChartLegend* l = chart->GetLegend();
  l->SetHorizontalAlignment(corner % 2 == 0 ? vtkChartLegend::RIGHT : vtkChartLegend::LEFT);
  l->SetVerticalAlignment(corner < 2 ? vtkChartLegend::TOP : vtkChartLegend::BOTTOM);
}

// Tries the four corners (top right, top left, bottom right, bottom left) for every legend at
// once, one render each; a legend that covers data in all four gets head room instead: the y
// axis is raised until the data sit below the box. Returns the points each legend covers in
// the end (0 unless even that failed).
std::vector<int> place_legends(vtkRenderWindow* win, vtkContextScene* scene, const std::vector<vtkChartXY*>& charts,
                               const Figure& f, int fs) {
  std::vector<int> covered(charts.size(), 0);
  std::vector<bool> settled(charts.size(), true);
  // The legend's box is read right after a render only: VTK measures its text with the
  // painter, which works inside a render (afterwards it answers from what it measured then).
  std::vector<LegendRect> box(charts.size(), LegendRect{0, 0, 0, 0});
  auto measure = [&](std::size_t k) {
    box[k] = legend_box(charts[k], scene->GetLastPainter());
    covered[k] = points_under(charts[k], f.panels[k], box[k], fs);
  };
  for (std::size_t k = 0; k < charts.size(); ++k) {
    // A panel without data shows no legend (and VTK cannot measure one it never drew).
    const bool shown = f.panels[k].legend && charts[k]->GetShowLegend();
    settled[k] = !shown || !f.place_legends;
    if (shown) measure(k);  // at VTK's place, the top right
    settled[k] = settled[k] || covered[k] == 0;
  }
  for (int corner = 1; corner <= 4; ++corner) {
    bool pending = false;
    for (std::size_t k = 0; k < charts.size(); ++k) {
      if (settled[k]) continue;
      pending = true;
      if (corner < 4) {
        align_legend(charts[k], corner);
        continue;
      }
      // Data in every corner: head room at the top right, the y axis raised until the data
      // sit below the legend's height.
      align_legend(charts[k], 0);
      vtkAxis* ya = charts[k]->GetAxis(vtkAxis::LEFT);
      const float* p1 = ya->GetPoint1();
      const float* p2 = ya->GetPoint2();
      const double h = p2[1] - p1[1], need = (box[k].y1 - box[k].y0) + fs;
      if (h > need) {
        const double lo = ya->GetMinimum(), hi = ya->GetMaximum();
        ya->SetBehavior(vtkAxis::FIXED);
        ya->SetRange(lo, lo + (hi - lo) * h / (h - need));
      }
    }
    if (!pending) break;
    win->Render();
    for (std::size_t k = 0; k < charts.size(); ++k)
      if (!settled[k]) {
        measure(k);
        settled[k] = covered[k] == 0;
      }
  }
  return covered;
}

}  // namespace

// Long title lines broken at spaces to fit the figure's width (text about 0.55 em per letter).
std::string wrap_title(const std::string& title, int width_px, int font_px) {
  const std::size_t max_chars = std::max<std::size_t>(20, std::size_t(width_px / (0.55 * font_px)));
  std::string out, line, word;
  auto flush_word = [&] {
    if (!line.empty() && line.size() + 1 + word.size() > max_chars) out += line + "\n", line.clear();
    line += (line.empty() ? "" : " ") + word;
    word.clear();
  };
  for (std::size_t i = 0; i <= title.size(); ++i) {
    const char ch = i < title.size() ? title[i] : '\n';
    if (ch == ' ' || ch == '\n') {
      if (!word.empty()) flush_word();
      if (ch == '\n') out += line + (i < title.size() ? "\n" : ""), line.clear();
    } else {
      word += ch;
    }
  }
  return out;
}

RgbImage render_figure(const Figure& fig, std::vector<int>* legend_covers) {
  const RenderSection section;  // first: the window and the charts go before it ends
  Figure f = fig;
  const int fs0 = f.font_px > 0 ? f.font_px : std::max(10, f.height / 60);
  f.title = wrap_title(f.title, f.width, fs0 + 4);
  auto win = make_offscreen_window(f.width, f.height);
  vtkNew<vtkRenderer> ren;
  ren->SetBackground(1, 1, 1);
  win->AddRenderer(ren);
  const int fs = f.font_px > 0 ? f.font_px : std::max(10, f.height / 60);
  const int lines = f.title.empty() ? 0 : 1 + int(std::count(f.title.begin(), f.title.end(), '\n'));
  const int title_px = lines * int(1.6 * (fs + 4)) + (lines ? fs : 0);

  vtkNew<vtkContextActor> actor;
  vtkNew<vtkChartMatrix> matrix;
  const int cols = std::max(1, f.columns);
  const int rows = std::max<int>(1, (int(f.panels.size()) + cols - 1) / cols);
  matrix->SetSize(vtkVector2i(cols, rows));
  // Axis labels and titles sit outside each chart's rectangle: leave room for them.
  matrix->SetBorders(6 * fs, 4 * fs, 2 * fs, title_px + fs);
  matrix->SetGutter(vtkVector2f(7.0f * fs, 5.0f * fs));
  std::vector<vtkChartXY*> charts;
  for (std::size_t k = 0; k < f.panels.size(); ++k) {
    const int c = int(k) % cols, r = rows - 1 - int(k) / cols;  // row 0 is the bottom one
    vtkNew<vtkChartXY> chart;
    matrix->SetChart(vtkVector2i(c, r), chart);
    fill_chart(chart, f.panels[k], fs);
    charts.push_back(chart);
  }
  actor->GetScene()->AddItem(matrix);
  ren->AddActor(actor);
  if (lines) {
    vtkNew<vtkTextActor> title;
    title->SetInput(f.title.c_str());
    style_text(title->GetTextProperty(), fs + 4);
    title->GetTextProperty()->SetJustificationToCentered();
    title->GetTextProperty()->SetVerticalJustificationToTop();
    title->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    title->GetPositionCoordinate()->SetValue(0.5, 1.0 - double(fs) / 2 / f.height);
    ren->AddActor2D(title);
  }
  win->Render();  // the layout and VTK's legend places, which place_legends measures
  const std::vector<int> covers = place_legends(win, actor->GetScene(), charts, f, fs);
  if (legend_covers) *legend_covers = covers;
  return read_window(win);
}

void write_figure(const Figure& f, const std::string& path) { write_picture(render_figure(f), path); }

}  // namespace chute
