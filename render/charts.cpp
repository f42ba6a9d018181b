#include "charts.hpp"

#include <algorithm>
#include <cmath>

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartMatrix.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkBrush.h>
#include <vtkPlot.h>
#include <vtkPlotArea.h>
#include <vtkPlotPoints.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkVector.h>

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
    if (c.line) {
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
      pts->SetMarkerSize(c.marker > 0 ? c.marker : std::max(6.0f, fs * 0.6f));
      pts->SetLabel(c.label);
      pts->SetLegendVisibility(!c.label.empty());
      if (c.hollow) {  // a white disc inside the marker: a ring (VTK's markers are filled)
        auto* inner = vtkPlotPoints::SafeDownCast(chart->AddPlot(vtkChart::POINTS));
        inner->SetInputData(t, "x", "y");
        inner->SetColor(255, 255, 255, 255);
        inner->SetMarkerStyle(vtkPlotPoints::CIRCLE);
        inner->SetMarkerSize(0.55f * std::max(6.0f, fs * 0.6f));
        inner->SetLegendVisibility(false);
      }
    }
  }
  // Markers at the ends of a scatter would be cut in half by the axes: pad the x range.
  bool markers = false;
  double xlo = HUGE_VAL, xhi = -HUGE_VAL;
  for (const auto& c : p.curves) {
    markers = markers || c.points;
    for (std::size_t k = 0; k < c.x.size(); ++k)
      if (finite_point(c, k)) xlo = std::min(xlo, c.x[k]), xhi = std::max(xhi, c.x[k]);
  }
  const bool bounded = std::isfinite(p.y_floor) || std::isfinite(p.y_ceiling);
  if ((markers && xlo < xhi) || bounded) {
    vtkAxis* y = chart->GetAxis(vtkAxis::LEFT);
    const double my = 0.06 * (yhi - ylo);
    double y0 = ylo - my, y1 = yhi + my;
    if (std::isfinite(p.y_floor)) y0 = std::max(y0, p.y_floor);
    if (std::isfinite(p.y_ceiling)) y1 = std::min(y1, p.y_ceiling);
    y->SetBehavior(vtkAxis::FIXED);
    y->SetRange(y0, y1);
  }
  if (markers && xlo < xhi) {
    vtkAxis* x = chart->GetAxis(vtkAxis::BOTTOM);
    const double m = 0.04 * (xhi - xlo);
    x->SetBehavior(vtkAxis::FIXED);
    x->SetRange(xlo - m, xhi + m);
  }
  if (p.legend) {
    chart->SetShowLegend(true);
    vtkChartLegend* l = chart->GetLegend();
    l->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    l->SetVerticalAlignment(vtkChartLegend::TOP);
    style_text(l->GetLabelProperties(), fs);
  }
}

}  // namespace

RgbImage render_figure(const Figure& f) {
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
  for (std::size_t k = 0; k < f.panels.size(); ++k) {
    const int c = int(k) % cols, r = rows - 1 - int(k) / cols;  // row 0 is the bottom one
    vtkNew<vtkChartXY> chart;
    matrix->SetChart(vtkVector2i(c, r), chart);
    fill_chart(chart, f.panels[k], fs);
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
  win->Render();
  return read_window(win);
}

void write_figure(const Figure& f, const std::string& path) { write_png(render_figure(f), path); }

}  // namespace chute
