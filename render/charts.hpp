#pragma once
// Figures of line plots in panels, drawn with VTK's chart classes (vtkChartXY in a
// vtkChartMatrix) on the off-screen context: the plotting layer of profiles, time series,
// sweep overlays and parameter panels.
#include <cmath>
#include <string>
#include <vector>

#include "image.hpp"
#include "style.hpp"

namespace chute {

struct Curve {
  std::vector<double> x, y;     // NaN points are skipped
  std::string label;            // legend entry ("" = not in the legend)
  Rgb colour{0, 0, 0};
  bool line = true, points = false;
  bool hollow = false;          // points drawn as rings (a run left out of the verdicts: not steady)
  float width = 2.0f;
  float marker = 0.0f;          // marker size in pixels (0 = from the font size)
  std::vector<double> lo, hi;   // optional shaded band (same x), e.g. y ± error
};

struct Span {  // a shaded interval of x across the whole panel (e.g. the averaging window)
  double x0 = 0, x1 = 0;
  std::string label;
};

struct Panel {
  std::string x_title, y_title;
  std::vector<Curve> curves;
  std::vector<Span> spans;
  bool legend = false;
  std::string empty_note;  // shown in the title when the panel has no data
  // The y axis never reaches beyond these (e.g. [0, 1] for a fraction); NaN = no bound.
  double y_floor = NAN, y_ceiling = NAN;
  std::vector<double> x_ticks;  // where the x axis has its ticks (empty = VTK's choice)
};

struct Figure {
  std::string title;        // one or more lines ('\n')
  int columns = 1;          // panels fill rows left to right, top to bottom
  std::vector<Panel> panels;
  int width = 1600, height = 1000;
  int font_px = 0;          // axis labels (titles a few pixels larger); 0 = height / 60
  bool place_legends = true;  // legends go to a corner free of data (false: top right, as VTK puts them)
};

// Long title lines are wrapped to the width. Legends are placed where they cover no data
// point; legend_covers (optional) receives, per panel, the points its legend still covers
// (0 wherever the placement succeeded).
RgbImage render_figure(const Figure& f, std::vector<int>* legend_covers = nullptr);
// Title lines longer than the width allows, broken at spaces (about 0.55 em per letter).
std::string wrap_title(const std::string& title, int width_px, int font_px);
void write_figure(const Figure& f, const std::string& png_path);

}  // namespace chute
