#include "grain_renderer.hpp"

#include <algorithm>
#include <vector>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCoordinate.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkLegendBoxActor.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointGaussianMapper.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include "annotation.hpp"
#include "grain_dataset.hpp"
#include "occlusion.hpp"
#include "offscreen_gl.hpp"
#include "style.hpp"

namespace chute {

namespace {

using clock_type = std::chrono::steady_clock;
double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

// Shades the flat impostor disc like a sphere under a head light: n_z = sqrt(1 - ρ²); the
// centre keeps the grain's exact colour. Outside the unit disc nothing is drawn.
const char* kSphereSplat =
    "//VTK::Color::Impl\n"
    "float rho2 = dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy);\n"
    "if (rho2 > 1.0) { discard; }\n"
    "float shade = 0.25 + 0.75 * sqrt(1.0 - rho2);\n"
    "ambientColor *= shade;\n"
    "diffuseColor *= shade;\n";

// Where the grains go on the picture: room for the title above and the legend on the right.
struct Layout {
  double left = 0.03, right = 0.74, bottom = 0.04, top = 0.90;  // fractions of the window
};

// A shaded disc in the grain's colour on a transparent square: the legend's symbol.
vtkSmartPointer<vtkImageData> disc_icon(const Rgb& c) {
  const int n = 48;
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(n, n, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 4);
  auto* p = static_cast<unsigned char*>(img->GetScalarPointer());
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double u = (x + 0.5) / n * 2 - 1, v = (y + 0.5) / n * 2 - 1, rho2 = u * u + v * v;
      const double shade = rho2 <= 1 ? 0.25 + 0.75 * std::sqrt(1 - rho2) : 0;
      unsigned char* q = p + 4 * (y * n + x);
      for (int k = 0; k < 3; ++k) q[k] = static_cast<unsigned char>(std::lround(c[k] * shade));
      q[3] = rho2 <= 1 ? 255 : 0;
    }
  return img;
}

vtkDataArray* need(vtkPointData* pd, const char* name) {
  vtkDataArray* a = pd->GetArray(name);
  if (!a) throw RenderError(std::string("grain data lack the point array '") + name + "'");
  return a;
}

}  // namespace

ColorBy parse_color_by(const std::string& s) {
  if (s == "sliding") return ColorBy::Sliding;
  if (s == "coordination") return ColorBy::Coordination;
  if (s == "velocity") return ColorBy::Velocity;
  throw std::invalid_argument("unknown colouring '" + s + "' (allowed: sliding, coordination, velocity)");
}

const char* to_string(ColorBy c) {
  switch (c) {
    case ColorBy::Sliding: return "sliding";
    case ColorBy::Coordination: return "coordination";
    case ColorBy::Velocity: return "velocity";
  }
  return "?";
}

std::array<std::string, 4> sliding_legend_labels(const std::array<double, 3>* shares) {
  std::array<std::string, 4> l = {"sliding", "sticking", "no contact", "base grain"};
  if (shares)
    for (int k = 0; k < 3; ++k) {
      char b[32];
      std::snprintf(b, sizeof b, "  %.0f %%", 100.0 * (*shares)[k]);
      l[k] += b;
    }
  for (auto& x : l) x = "  " + x;
  return l;
}

std::string frame_title(double theta_deg, double mu, double k_n, double h, double t) {
  char buf[256];
  std::string hs;
  if (h > 0) {
    std::snprintf(buf, sizeof buf, "    H = %.4g d", h);
    hs = buf;
  }
  std::snprintf(buf, sizeof buf, "θ = %.4g°    μ = %.3g    k_n = %s mg/d%s    t = %.2f √(d/g)", theta_deg, mu,
                pretty_number(k_n).c_str(), hs.c_str(), t);
  return buf;
}

struct GrainRenderer::Impl {
  RenderOptions opt;
  RenderStats stats;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> win;
  vtkNew<vtkRenderer> ren;
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkPointGaussianMapper> mapper;
  vtkNew<vtkActor> actor;
  vtkNew<vtkTextActor> title;
  vtkNew<vtkScalarBarActor> bar;     // colour bar (coordination, velocity)
  vtkNew<vtkLegendBoxActor> legend;  // categories (sliding)
  bool legend_is_box = false;
  vtkNew<vtkLookupTable> lut;
  bool camera_set = false;
  double view_height = 1.0;  // world units spanned by the window's height
  double camera_theta = 0.0; // slope the camera was tilted for
  int coordination_levels = 0;  // top of the coordination bar now
  std::array<double, 3> shares{0, 0, 0};
  using PixelBox = std::array<double, 4>;  // x0, y0, x1, y1 in pixels, y down
  PixelBox grains_px{0, 0, 0, 0};  // the framed box as the camera shows it
  PixelBox arrows_px{0, 0, 0, 0};  // the arrows of gravity and flow (all 0: none)
  double arrows_x = 0, arrows_y = 0;
  int arrows_size = 0;

  int title_px() const { return std::max(14, int(std::lround(0.042 * opt.height))); }
  int legend_px() const { return std::max(12, int(std::lround(0.034 * opt.height))); }

  explicit Impl(const RenderOptions& o) : opt(o) {
    if (opt.width < 16 || opt.height < 16) throw RenderError("picture size must be at least 16 x 16 pixels");
    win = make_offscreen_window(opt.width, opt.height);
    win->AddRenderer(ren);
    ren->SetBackground(kColourBackground[0] / 255.0, kColourBackground[1] / 255.0, kColourBackground[2] / 255.0);
    mapper->SetInputData(poly);
    mapper->SetScaleArray("radius");
    mapper->SetScaleFactor(1.0);
    mapper->EmissiveOff();
    mapper->SetTriangleScale(2.0);  // smallest triangle that holds the unit disc
    mapper->SetSplatShaderCode(kSphereSplat);
    mapper->SetScalarModeToUsePointFieldData();
    mapper->SelectColorArray("rgb");
    mapper->SetColorModeToDirectScalars();
    mapper->ScalarVisibilityOn();
    actor->SetMapper(mapper);
    ren->AddActor(actor);
    if (opt.annotate) {
      style_text(title->GetTextProperty(), title_px());
      title->GetTextProperty()->SetJustificationToLeft();
      title->GetTextProperty()->SetVerticalJustificationToTop();
      title->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
      title->GetPositionCoordinate()->SetValue(0.02, 0.975);
      ren->AddActor2D(title);
      setup_legend();
      if (opt.legend) ren->AddActor2D(legend_is_box ? static_cast<vtkProp*>(legend.GetPointer()) : bar.GetPointer());
    }
  }

  void setup_legend() {
    const int fs = legend_px();
    bar->SetLookupTable(lut);
    bar->SetOrientationToVertical();
    bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    bar->SetPosition(0.84, 0.12);
    bar->SetPosition2(0.14, 0.72);
    bar->SetMaximumWidthInPixels(std::max(40, opt.width / 10));
    bar->UnconstrainedFontSizeOn();
    style_text(bar->GetTitleTextProperty(), fs + 2);
    style_text(bar->GetLabelTextProperty(), fs);
    style_text(bar->GetAnnotationTextProperty(), fs);
    bar->SetTextPositionToSucceedScalarBar();
    lut->SetNanColor(kColourBase[0] / 255.0, kColourBase[1] / 255.0, kColourBase[2] / 255.0, 1);
    switch (opt.color) {
      case ColorBy::Sliding: {
        // A legend of the four states, sliding on top, drawn as filled discs.
        const Rgb cs[4] = {kColourSliding, kColourSticking, kColourNoContact, kColourBase};
        const auto names = sliding_legend_labels(nullptr);
        legend->SetNumberOfEntries(4);
        // Icons only; VTK insists on a symbol too, so give it one point and no cells (invisible).
        vtkNew<vtkPolyData> no_symbol;
        vtkNew<vtkPoints> one;
        one->InsertNextPoint(0, 0, 0);
        no_symbol->SetPoints(one);
        for (int k = 0; k < 4; ++k) {
          double black[3] = {0, 0, 0};  // the entry colour is the text's; the icon keeps its own
          legend->SetEntry(k, no_symbol, disc_icon(cs[k]), names[k].c_str(), black);
        }
        style_text(legend->GetEntryTextProperty(), fs);
        legend->BorderOff();
        legend->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
        legend->GetPositionCoordinate()->SetValue(0.755, 0.50);
        legend->GetPosition2Coordinate()->SetValue(0.235, 0.20);
        legend_is_box = true;
        break;
      }
      case ColorBy::Coordination: {
        set_coordination_levels(opt.coordination_max > 0 ? opt.coordination_max : 6);
        bar->SetTitle("contacts\nper grain");
        bar->DrawAnnotationsOff();
        break;
      }
      case ColorBy::Velocity: {
        lut->SetNumberOfTableValues(256);
        for (int k = 0; k < 256; ++k) {
          const Rgb c = viridis(k / 255.0);
          lut->SetTableValue(k, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, 1.0);
        }
        lut->SetTableRange(0, 1);
        lut->Build();
        bar->SetTitle("|v| / √(gd)");
        bar->SetNumberOfLabels(5);
        bar->SetLabelFormat("%.3g");
        bar->DrawAnnotationsOff();
        break;
      }
    }
  }

  // The discrete coordination bar 0 … top (a frame's largest count, so the colours span the data).
  void set_coordination_levels(int top) {
    top = std::max(1, top);
    if (top == coordination_levels) return;
    coordination_levels = top;
    const int n = top + 1;
    lut->SetNumberOfTableValues(n);
    lut->SetTableRange(-0.5, n - 0.5);
    for (int k = 0; k < n; ++k) {
      const Rgb c = viridis(double(k) / (n - 1));
      lut->SetTableValue(k, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, 1.0);
    }
    lut->Build();
    vtkNew<vtkDoubleArray> ticks;
    for (int k = 0; k < n; ++k) ticks->InsertNextValue(k);
    bar->SetCustomLabels(ticks);
    bar->UseCustomLabelsOn();
    bar->SetLabelFormat("%.0f");
  }

  // Fits the parallel-projection camera to the grains' bounds inside the layout.
  void fit_camera(const double b[6], double theta_deg, double reserve_left_px = 0) {
    vtkCamera* cam = ren->GetActiveCamera();
    cam->ParallelProjectionOn();
    const double c[3] = {0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])};
    // From the front (−y), a little to the left and above: the flow runs left to right. With
    // tilt, "above" and "up" are the lab's (the chute frame's x and z turned by θ about y), and
    // the view is lower, so the base is seen as a line sloping down by θ.
    const double th = opt.tilt ? theta_deg * M_PI / 180.0 : 0.0;
    const double side = opt.tilt ? -0.25 : -0.42, above = opt.tilt ? 0.22 : 0.50;
    double dir[3] = {side * std::cos(th) - above * std::sin(th), -1.0, side * std::sin(th) + above * std::cos(th)};
    const double dn = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    const double diag = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
                                  (b[5] - b[4]) * (b[5] - b[4]));
    const double dist = 2.0 * diag + 10.0;
    cam->SetFocalPoint(c);
    cam->SetPosition(c[0] + dist * dir[0] / dn, c[1] + dist * dir[1] / dn, c[2] + dist * dir[2] / dn);
    cam->SetViewUp(-std::sin(th), 0, std::cos(th));
    cam->OrthogonalizeViewUp();
    // Extents of the bounding box on the camera's right and up axes.
    double up[3], fwd[3], right[3];
    cam->GetViewUp(up);
    cam->GetDirectionOfProjection(fwd);
    right[0] = fwd[1] * up[2] - fwd[2] * up[1];
    right[1] = fwd[2] * up[0] - fwd[0] * up[2];
    right[2] = fwd[0] * up[1] - fwd[1] * up[0];
    double rmin = HUGE_VAL, rmax = -HUGE_VAL, umin = HUGE_VAL, umax = -HUGE_VAL;
    for (int k = 0; k < 8; ++k) {
      const double p[3] = {b[k & 1] - c[0], b[2 + ((k >> 1) & 1)] - c[1], b[4 + ((k >> 2) & 1)] - c[2]};
      const double r = p[0] * right[0] + p[1] * right[1] + p[2] * right[2];
      const double u = p[0] * up[0] + p[1] * up[1] + p[2] * up[2];
      rmin = std::min(rmin, r), rmax = std::max(rmax, r), umin = std::min(umin, u), umax = std::max(umax, u);
    }
    Layout L = opt.annotate ? Layout{} : Layout{0.02, 0.98, 0.02, 0.98};
    L.left = std::max(L.left, reserve_left_px / opt.width);
    const double aspect = double(opt.width) / opt.height;
    // World height of the window so that the box fits the layout's rectangle both ways.
    view_height = std::max((umax - umin) / (L.top - L.bottom), (rmax - rmin) / ((L.right - L.left) * aspect));
    cam->SetParallelScale(0.5 * view_height);
    // Shift so the box's extents land in the layout rectangle's centre.
    const double want_r = ((0.5 * (L.left + L.right)) - 0.5) * view_height * aspect;
    const double want_u = ((0.5 * (L.bottom + L.top)) - 0.5) * view_height;
    const double sr = 0.5 * (rmin + rmax) - want_r, su = 0.5 * (umin + umax) - want_u;
    double fp[3], pos[3];
    cam->GetFocalPoint(fp);
    cam->GetPosition(pos);
    for (int i = 0; i < 3; ++i) {
      const double s = sr * right[i] + su * up[i];
      fp[i] += s;
      pos[i] += s;
    }
    cam->SetFocalPoint(fp);
    cam->SetPosition(pos);
    ren->ResetCameraClippingRange(b[0] - 1, b[1] + 1, b[2] - 1, b[3] + 1, b[4] - 1, b[5] + 1);
    camera_set = true;
    camera_theta = theta_deg;
    const double px = opt.height / view_height;  // pixels per world unit
    grains_px = {0.5 * opt.width + (rmin - sr) * px, 0.5 * opt.height - (umax - su) * px,
                 0.5 * opt.width + (rmax - sr) * px, 0.5 * opt.height - (umin - su) * px};
    if (!place_arrows() && reserve_left_px == 0) {
      // No room beside the grains (a tiny box fills the view): the grains give up a strip.
      const int fs = std::max(10, int(std::lround(0.8 * arrow_label_px())));
      const auto e = gravity_and_flow_extent(opt.tilt ? theta_deg : 0.0, fs);
      fit_camera(b, theta_deg, e[2] - e[0] + 3 * margin_px());
    }
  }

  int arrow_label_px() const { return opt.arrows_px > 0 ? opt.arrows_px : legend_px(); }
  double margin_px() const { return 2.0 + 0.01 * opt.height; }

  // What the arrows must not cover: the grains, the title line, the legend or colour bar.
  std::vector<PixelBox> taken() const {
    const double W = opt.width, H = opt.height, m = margin_px();
    std::vector<PixelBox> t{{grains_px[0] - m, grains_px[1] - m, grains_px[2] + m, grains_px[3] + m}};
    if (!opt.annotate) return t;
    t.push_back({0, 0, W, 0.025 * H + 1.4 * title_px() + m});
    if (opt.legend)
      t.push_back(legend_is_box ? PixelBox{0.755 * W - m, 0.30 * H - m, W, 0.50 * H + m}
                                : PixelBox{0.84 * W - m, 0.16 * H - m, W, 0.88 * H + m});
    return t;
  }

  // The arrows where they cover nothing in taken(), as near as can be to the left of the picture
  // at 60 % of its height; smaller when they do not fit. False when nowhere is free.
  bool place_arrows() {
    arrows_px = {0, 0, 0, 0};
    arrows_size = 0;
    if (opt.arrows_px < 0) return true;
    const std::vector<PixelBox> busy = taken();
    const double W = opt.width, H = opt.height, m = margin_px(), step = std::max(2.0, H / 120);
    for (double scale : {1.0, 0.8, 0.65}) {
      const int fs = std::max(10, int(std::lround(scale * arrow_label_px())));
      const auto e = gravity_and_flow_extent(opt.tilt ? camera_theta : 0.0, fs);
      const double w = e[2] - e[0], h = e[3] - e[1];
      double best = HUGE_VAL;
      for (double y0 = m; y0 + h <= H - m; y0 += step)
        for (double x0 = m; x0 + w <= W - m; x0 += step) {
          const PixelBox r{x0, y0, x0 + w, y0 + h};
          bool free = true;
          for (const PixelBox& t : busy) free = free && (r[2] <= t[0] || r[0] >= t[2] || r[3] <= t[1] || r[1] >= t[3]);
          const double d = std::hypot(x0 - m, (y0 + 0.5 * h - 0.6 * H) / 2);
          if (free && d < best) {
            best = d;
            arrows_px = r;
            arrows_x = x0 - e[0];
            arrows_y = y0 - e[1];
            arrows_size = fs;
          }
        }
      if (arrows_size > 0) return true;
    }
    return false;
  }

  // Colours per grain, and the flowing grains' shares of the sliding states.
  std::vector<Rgb> colours(vtkPointData* pd, vtkIdType n) {
    vtkDataArray* fixed = need(pd, "fixed");
    std::vector<Rgb> colour(n);
    std::array<double, 4> count{0, 0, 0, 0};  // by SlidingState
    vtkDataArray* st = pd->GetArray("sliding_state");
    vtkDataArray* z = need(pd, "coordination");
    vtkDataArray* sl = st ? nullptr : need(pd, "sliding_contacts");
    std::vector<int> state(n);
    for (vtkIdType k = 0; k < n; ++k) {
      state[k] = st ? std::clamp(int(st->GetTuple1(k)), 0, 3)
                    : fixed->GetTuple1(k) ? kStateBase : z->GetTuple1(k) == 0 ? kStateNoContact
                                                       : sl->GetTuple1(k) == 0 ? kStateSticking : kStateSliding;
      count[state[k]] += 1;
    }
    const double flowing = count[kStateSliding] + count[kStateSticking] + count[kStateNoContact];
    shares = {count[kStateSliding] / std::max(1.0, flowing), count[kStateSticking] / std::max(1.0, flowing),
              count[kStateNoContact] / std::max(1.0, flowing)};
    switch (opt.color) {
      case ColorBy::Sliding: {
        const Rgb cs[4] = {kColourBase, kColourNoContact, kColourSticking, kColourSliding};
        for (vtkIdType k = 0; k < n; ++k) colour[k] = cs[state[k]];
        const auto labels = sliding_legend_labels(&shares);
        for (int k = 0; k < 4; ++k) legend->SetEntryString(k, labels[k].c_str());
        break;
      }
      case ColorBy::Coordination: {
        int top = opt.coordination_max;
        if (top <= 0)
          for (vtkIdType k = 0; k < n; ++k)
            if (!fixed->GetTuple1(k)) top = std::max(top, int(z->GetTuple1(k)));
        set_coordination_levels(top);
        for (vtkIdType k = 0; k < n; ++k) {
          double c[3];
          lut->GetColor(std::min<double>(z->GetTuple1(k), coordination_levels), c);
          colour[k] = fixed->GetTuple1(k) ? kColourBase
                                          : Rgb{std::uint8_t(std::lround(255 * c[0])), std::uint8_t(std::lround(255 * c[1])),
                                                std::uint8_t(std::lround(255 * c[2]))};
        }
        break;
      }
      case ColorBy::Velocity: {
        vtkDataArray* v = need(pd, "velocity");
        std::vector<double> speed(n);
        double vmax = opt.velocity_max;
        for (vtkIdType k = 0; k < n; ++k) {
          const double* t = v->GetTuple3(k);
          speed[k] = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
          if (opt.velocity_max <= 0 && !fixed->GetTuple1(k)) vmax = std::max(vmax, speed[k]);
        }
        if (!(vmax > 0)) vmax = 1.0;
        lut->SetTableRange(0, vmax);
        for (vtkIdType k = 0; k < n; ++k) colour[k] = fixed->GetTuple1(k) ? kColourBase : viridis(speed[k] / vmax);
        break;
      }
    }
    return colour;
  }

  // The grains that go to OpenGL: with the cutaway only the back half, and of those only the
  // ones that can change a pixel.
  std::vector<std::int32_t> chosen(const std::vector<double>& xyz, const std::vector<double>& rad, const FrameMeta& m) {
    const std::size_t n = rad.size();
    std::vector<std::int32_t> idx;
    for (std::size_t k = 0; k < n; ++k)
      if (!opt.cutaway || !(m.ly > 0) || xyz[3 * k + 1] >= 0.5 * m.ly) idx.push_back(std::int32_t(k));
    if (!opt.cull_hidden) return idx;
    std::vector<double> x(3 * idx.size()), r(idx.size());
    for (std::size_t q = 0; q < idx.size(); ++q) {
      for (int i = 0; i < 3; ++i) x[3 * q + i] = xyz[3 * idx[q] + i];
      r[q] = rad[idx[q]];
    }
    std::vector<std::int32_t> keep = visible_grains(x.data(), r.data(), idx.size(), ren->GetActiveCamera(),
                                                    ScreenGeometry{opt.width, opt.height, 2});
    for (auto& k : keep) k = idx[k];
    return keep;
  }

  void upload(const std::vector<std::int32_t>& keep, const std::vector<double>& xyz, const std::vector<double>& rad,
              const std::vector<Rgb>& colour) {
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    pts->SetNumberOfPoints(vtkIdType(keep.size()));
    vtkNew<vtkDoubleArray> r;
    r->SetName("radius");
    r->SetNumberOfTuples(vtkIdType(keep.size()));
    vtkNew<vtkUnsignedCharArray> rgb;
    rgb->SetName("rgb");
    rgb->SetNumberOfComponents(3);
    rgb->SetNumberOfTuples(vtkIdType(keep.size()));
    for (std::size_t m = 0; m < keep.size(); ++m) {
      const std::int32_t k = keep[m];
      pts->SetPoint(vtkIdType(m), &xyz[3 * k]);
      r->SetValue(vtkIdType(m), rad[k]);
      rgb->SetTypedTuple(vtkIdType(m), colour[k].data());
    }
    poly->Initialize();
    poly->SetPoints(pts);
    poly->GetPointData()->AddArray(r);
    poly->GetPointData()->AddArray(rgb);
    poly->Modified();
  }

  RgbImage render(vtkUnstructuredGrid* g) {
    vtkPointData* pd = g->GetPointData();
    const vtkIdType n = g->GetNumberOfPoints();
    vtkDataArray* radius = need(pd, "radius");
    std::vector<double> xyz(3 * n), rad(n);
    double b[6] = {HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
    for (vtkIdType k = 0; k < n; ++k) {
      g->GetPoint(k, &xyz[3 * k]);
      rad[k] = radius->GetTuple1(k);
      for (int i = 0; i < 3; ++i) {
        b[2 * i] = std::min(b[2 * i], xyz[3 * k + i] - rad[k]);
        b[2 * i + 1] = std::max(b[2 * i + 1], xyz[3 * k + i] + rad[k]);
      }
    }
    if (n == 0) b[0] = b[2] = b[4] = -1, b[1] = b[3] = b[5] = 1;
    // Frame the periodic box rather than wherever the grains happen to be.
    const FrameMeta meta = read_frame_meta(g);
    if (meta.lx > 0 && meta.ly > 0 && n > 0) b[0] = 0, b[1] = meta.lx, b[2] = 0, b[3] = meta.ly;
    if (!camera_set) fit_camera(b, meta.theta_deg);
    ren->ResetCameraClippingRange(b[0] - 1, b[1] + 1, b[2] - 1, b[3] + 1, b[4] - 1, b[5] + 1);

    const std::vector<Rgb> colour = colours(pd, n);
    const auto tc = clock_type::now();
    const std::vector<std::int32_t> keep = chosen(xyz, rad, meta);
    stats.cull_s = opt.cull_hidden ? seconds_since(tc) : 0.0;
    upload(keep, xyz, rad, colour);

    if (opt.annotate) title->SetInput(frame_title(meta.theta_deg, meta.mu, meta.k_n, meta.h_nominal, meta.time).c_str());
    const auto td = clock_type::now();
    win->Render();
    RgbImage img = read_window(win);
    if (opt.annotate && arrows_size > 0)
      draw_gravity_and_flow(img, opt.tilt ? camera_theta : 0.0, arrows_x, arrows_y, arrows_size);
    stats.draw_s = seconds_since(td);
    stats.grains = std::size_t(n);
    stats.drawn = keep.size();
    return img;
  }
};

// The window is made, drawn with and released inside RenderSections (render/offscreen_gl.hpp).
GrainRenderer::GrainRenderer(const RenderOptions& opt) {
  const RenderSection section;
  impl_ = std::make_unique<Impl>(opt);
}
GrainRenderer::~GrainRenderer() {
  try {
    const RenderSection section;
    impl_.reset();
  } catch (const RenderError&) {  // (the context worked when the window was made)
    impl_.reset();
  }
}
RgbImage GrainRenderer::render(vtkUnstructuredGrid* g) {
  const RenderSection section;
  return impl_->render(g);
}
void GrainRenderer::reset_camera() { impl_->camera_set = false; }
void GrainRenderer::set_velocity_max(double v) { impl_->opt.velocity_max = v; }
const RenderStats& GrainRenderer::stats() const { return impl_->stats; }
const RenderOptions& GrainRenderer::options() const { return impl_->opt; }
std::array<double, 3> GrainRenderer::sliding_shares() const { return impl_->shares; }
double GrainRenderer::pixels_per_unit() const { return impl_->opt.height / impl_->view_height; }
std::array<double, 4> GrainRenderer::grains_box() const { return impl_->grains_px; }
std::array<double, 4> GrainRenderer::arrows_box() const { return impl_->arrows_px; }

std::array<double, 2> GrainRenderer::project(const double world[3]) const {
  const RenderSection section;
  vtkNew<vtkCoordinate> c;
  c->SetCoordinateSystemToWorld();
  c->SetValue(world[0], world[1], world[2]);
  const double* d = c->GetComputedDoubleDisplayValue(impl_->ren);
  return {d[0], impl_->opt.height - d[1]};
}

}  // namespace chute
