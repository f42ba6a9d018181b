#pragma once
// Pictures of the grains, off-screen: sphere impostors coloured by sliding state
// (categorical, with a legend), coordination or speed (colour bar), under a title line with
// θ, μ, k_n, H and t. Reads the same data set that is written to vtk/grains_NNNNNN.vtu.
#include <array>
#include <memory>
#include <string>

#include "image.hpp"

class vtkUnstructuredGrid;

namespace chute {

enum class ColorBy { Sliding, Coordination, Velocity };
ColorBy parse_color_by(const std::string& s);  // throws std::invalid_argument naming the choices
const char* to_string(ColorBy c);

struct RenderOptions {
  int width = 1600, height = 1200;  // pixels
  ColorBy color = ColorBy::Sliding;
  bool cull_hidden = true;          // send only grains that can show (see occlusion.hpp)
  bool annotate = true;             // title line, legend or colour bar, arrows for gravity and flow
  bool legend = true;               // the legend or colour bar (a figure of panels draws one for all)
  bool tilt = true;                 // seen with the lab's vertical up: the base slopes down by θ
  bool cutaway = false;             // only the back half (y > ly/2): the mid-plane's grains show
  double velocity_max = 0.0;        // top of the speed colour bar, sqrt(gd) (0 = this frame's largest)
  int coordination_max = 0;         // top of the coordination colour bar (0 = this frame's largest)
  // Labels of the gravity and flow arrows this many pixels high (0 = the legend's size; the
  // arrows shrink to fit; -1 = no arrows). They go where no grain, title or legend is; when a
  // box fills the view the grains give up a strip on the left for them.
  int arrows_px = 0;
};

struct RenderStats {
  std::size_t grains = 0, drawn = 0;  // in the data set, sent to OpenGL
  double cull_s = 0, draw_s = 0;      // wall seconds: visibility test, render + read back
};

class GrainRenderer {
 public:
  explicit GrainRenderer(const RenderOptions& opt);  // creates the off-screen window (RenderError)
  ~GrainRenderer();
  GrainRenderer(const GrainRenderer&) = delete;
  GrainRenderer& operator=(const GrainRenderer&) = delete;

  // The camera is fitted to the first frame's grains and then kept (movies do not jump).
  RgbImage render(vtkUnstructuredGrid* grains);
  void reset_camera();
  void set_velocity_max(double v);

  // Pixel position (x right, y down from the top-left corner) of a world point in the view of
  // the last render, as OpenGL projects it.
  std::array<double, 2> project(const double world[3]) const;
  // Pixels per unit length at that point (the on-screen radius of a grain of radius 1).
  double pixels_per_unit() const;
  // In the last render's pixels (x0, y0, x1, y1; y down): the framed box's bounds as projected
  // (every grain lies inside), and the arrows of gravity and flow (all 0 when none were drawn).
  std::array<double, 4> grains_box() const;
  std::array<double, 4> arrows_box() const;
  const RenderStats& stats() const;
  // Shares of the flowing grains in each sliding state of the last render (sliding, sticking,
  // no contact), for legends.
  std::array<double, 3> sliding_shares() const;
  const RenderOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The sliding-state legend's entries (sliding, sticking, no contact, base), with the flowing
// grains' shares when given ("≥ 1 sliding contact: 23 %").
std::array<std::string, 4> sliding_legend_labels(const std::array<double, 3>* shares);

// Title line of a frame: "θ = 24°   μ = 0.5   k_n = 5.6·10⁶ mg/d   H = 20 d   t = 12.5 √(d/g)"
// (H left out when h <= 0, i.e. unknown).
std::string frame_title(double theta_deg, double mu, double k_n, double h, double t);

}  // namespace chute
