// The demo's pictures, from the runs' VTK frames, through render/ (VTK, off-screen OpenGL):
// one renderer for every panel, so camera and colours are the same in each; panels are laid
// side by side in μ order under one title line (what the numbers showed), one legend and one
// clock, each panel with its μ and its share of sliding grains. Every panel shows the same
// simulated time. Without render/ in the build the demo makes its numbers, table and summary
// only, and says so.
#include "classroom/demo_render.hpp"

#if __has_include("grain_renderer.hpp") && __has_include("movie_encoder.hpp") && __has_include("charts.hpp")
#define CHUTELAB_DEMO_PICTURES 1
#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>

#include "annotation.hpp"
#include "charts.hpp"
#include "grain_dataset.hpp"
#include "grain_renderer.hpp"
#include "image.hpp"
#include "movie_encoder.hpp"
#include "style.hpp"
#include "vtk_series.hpp"
#endif

namespace chute {

#ifndef CHUTELAB_DEMO_PICTURES

std::vector<std::string> demo_render_sets(const DemoSpec&, double) { return {}; }

DemoRenderResult render_demo(const DemoSpec&, const std::string&, const std::vector<DemoPoint>&) {
  DemoRenderResult r;
  r.note = "pictures, movie and plot not made: this build has no off-screen renderer (render/)";
  return r;
}

#else

namespace {

Panel versus_mu(const std::vector<DemoPoint>& pts, Measured DemoPoint::*q, const std::string& y_title, float marker) {
  Panel p;
  p.x_title = "grain friction μ";
  p.y_title = y_title;
  Curve c;
  c.points = true;
  c.marker = marker;
  c.colour = curve_colour(0);
  std::vector<double> lo, hi;
  for (const auto& d : pts) {
    if (d.rc != 0) continue;
    const Measured m = d.*q;
    c.x.push_back(d.mu);
    c.y.push_back(m.v);
    const double e = std::isfinite(m.err) ? m.err : 0.0;
    lo.push_back(m.v - e);
    hi.push_back(m.v + e);
  }
  p.x_ticks = c.x;  // one tick per panel's μ: no crowded labels at projector font sizes
  p.curves.push_back(c);
  // ±1 standard error: a bar with caps wider than the marker, so it shows even when shorter.
  const double cap = 0.025 * (c.x.empty() ? 1.0 : std::max(0.1, c.x.back() - c.x.front()));
  for (std::size_t k = 0; k < c.x.size(); ++k) {
    for (const auto& seg : {std::pair{std::vector<double>{c.x[k], c.x[k]}, std::vector<double>{lo[k], hi[k]}},
                            std::pair{std::vector<double>{c.x[k] - cap, c.x[k] + cap}, std::vector<double>{lo[k], lo[k]}},
                            std::pair{std::vector<double>{c.x[k] - cap, c.x[k] + cap}, std::vector<double>{hi[k], hi[k]}}}) {
      Curve bar;
      bar.x = seg.first;
      bar.y = seg.second;
      bar.colour = Rgb{0, 0, 0};
      bar.width = 2.5f;
      p.curves.push_back(bar);
    }
  }
  if (c.x.empty()) p.empty_note = "no finished run";
  return p;
}

void write_plot(const DemoSpec& spec, const std::string& dir, const std::vector<DemoPoint>& pts) {
  Figure fig;
  fig.title = demo_headline(pts) + "\ndepth averages of the flowing layer (±1 standard error)";
  fig.columns = 2;
  fig.width = 1400;
  fig.height = 1000;
  fig.font_px = 32;  // 3.2 % of the height: readable on a projector
  const float marker = 14.0f;
  fig.panels = {versus_mu(pts, &DemoPoint::vx, "⟨V_x⟩ / √(gd)", marker), versus_mu(pts, &DemoPoint::T, "⟨T⟩ / gd", marker),
                versus_mu(pts, &DemoPoint::chi, "⟨χ⟩ sliding", marker), versus_mu(pts, &DemoPoint::zeta, "ζ = ⟨χ⟩⟨Z_c⟩", marker)};
  fig.panels[2].y_floor = 0.0;
  fig.panels[2].y_ceiling = 1.0;
  (void)spec;
  write_figure(fig, dir + "/plot.png");
}

// The runs' frames, paired by simulated time: frame f of every panel is at the same t.
struct Frames {
  std::vector<const DemoPoint*> runs;
  std::vector<std::vector<SeriesFrame>> series;
  std::size_t count = 0;
};

Frames common_frames(const std::vector<DemoPoint>& pts) {
  Frames fr;
  for (const auto& p : pts) {
    if (p.rc != 0) continue;
    auto frames = read_series(p.dir);
    frames.erase(std::remove_if(frames.begin(), frames.end(), [](const SeriesFrame& f) { return f.grains.empty(); }),
                 frames.end());
    if (frames.empty()) continue;
    fr.runs.push_back(&p);
    fr.series.push_back(std::move(frames));
  }
  if (fr.series.empty()) return fr;
  // Keep the frames whose times every run has (the longer runs stopped writing at the same t).
  std::vector<double> times;
  for (const auto& f : fr.series.front()) times.push_back(f.time);
  for (auto& s : fr.series) {
    std::vector<SeriesFrame> kept;
    for (const auto& f : s)
      if (std::any_of(times.begin(), times.end(), [&](double t) { return std::fabs(t - f.time) < 1e-6; })) kept.push_back(f);
    s = std::move(kept);
  }
  fr.count = fr.series.front().size();
  for (const auto& s : fr.series) fr.count = std::min(fr.count, s.size());
  return fr;
}

// Title, legend and clock above the panels; each panel's μ and sliding share on it.
class PanelFigure {
 public:
  PanelFigure(const DemoSpec& spec, const std::vector<DemoPoint>& pts, std::size_t panels)
      : spec_(spec), headline_(demo_headline(pts)), panels_(int(panels)) {
    const int h = spec.panel_height;
    title_px_ = std::max(14, int(std::lround(0.085 * h)));
    text_px_ = std::max(12, int(std::lround(0.065 * h)));
    header_ = int(std::lround(2.9 * title_px_));
    // The arrows of gravity and flow get a column of their own left of the panels, where no
    // grain is whatever the box (even width: the movie's H.264 frames need one).
    const auto e = gravity_and_flow_extent(0.0, text_px_);  // the widest: a level chute
    arrows_w_ = 2 * int(std::ceil(0.5 * (e[2] - e[0] + 0.8 * text_px_)));
  }
  int width() const { return arrows_w_ + panels_ * spec_.panel_width; }
  int panel_x(std::size_t k) const { return arrows_w_ + int(k) * spec_.panel_width; }
  int height() const { return header_ + spec_.panel_height; }

  RgbImage compose(const std::vector<RgbImage>& row, const std::vector<std::array<double, 3>>& shares,
                   const std::vector<double>& mu, double t, double theta) const {
    RgbImage out = blank_image(width(), height());
    draw_text(out, headline_, int(0.4 * title_px_), int(0.2 * title_px_), title_px_, Anchor::TopLeft, {0, 0, 0}, true);
    char clock[64];
    std::snprintf(clock, sizeof clock, "t = %.1f √(d/g)", t);
    draw_text(out, clock, width() - int(0.4 * title_px_), int(0.2 * title_px_), title_px_, Anchor::TopRight);
    legend(out, int(1.65 * title_px_));
    for (std::size_t k = 0; k < row.size(); ++k) {
      const int x0 = panel_x(k);
      paste(out, row[k], x0, header_);
      char b[96];
      std::snprintf(b, sizeof b, "μ = %g: %.0f %% of grains slide", mu[k], 100 * shares[k][0]);
      draw_text(out, b, x0 + spec_.panel_width / 2, header_ + int(0.15 * text_px_), text_px_, Anchor::TopCentre);
    }
    const auto e = gravity_and_flow_extent(theta, text_px_);
    draw_gravity_and_flow(out, theta, 0.5 * (arrows_w_ - e[2] - e[0]),
                          header_ + 0.5 * (spec_.panel_height - e[3] - e[1]), text_px_);
    return out;
  }

 private:
  void legend(RgbImage& out, int y) const {
    if (spec_.color != "sliding") {
      draw_text(out, spec_.color == "velocity" ? "colour: speed |v| (same scale in every panel)"
                                               : "colour: contacts per grain (same scale in every panel)",
                int(0.4 * title_px_), y, text_px_);
      return;
    }
    const std::pair<Rgb, const char*> entries[] = {{kColourSliding, "≥ 1 sliding contact"},
                                                   {kColourSticking, "sticking contacts only"},
                                                   {kColourNoContact, "no contact"},
                                                   {kColourBase, "base"}};
    int x = int(0.4 * title_px_);
    for (const auto& [c, name] : entries) {
      const int r = text_px_ / 2;
      draw_disc(out, x + r, y + int(0.6 * text_px_), r, c);
      x += 2 * r + text_px_ / 3;
      x += draw_text(out, name, x, y, text_px_).first + text_px_;
    }
  }
  const DemoSpec& spec_;
  std::string headline_;
  int panels_, title_px_ = 0, text_px_ = 0, header_ = 0, arrows_w_ = 0;
};

// The panels at frame f: one renderer, its camera fitted to the first picture drawn (the
// highest μ's, the most dilated flow) and then kept.
std::vector<RgbImage> render_row(GrainRenderer& r, const Frames& fr, std::size_t f,
                                 std::vector<std::array<double, 3>>* shares, double* t, double* theta) {
  std::vector<RgbImage> row(fr.runs.size());
  shares->assign(fr.runs.size(), {0, 0, 0});
  for (std::size_t k = fr.runs.size(); k-- > 0;) {
    auto grains = read_vtu(fr.runs[k]->dir + "/" + fr.series[k][f].grains);
    const FrameMeta m = read_frame_meta(grains);
    *t = m.time;
    *theta = m.theta_deg;
    row[k] = r.render(grains);
    (*shares)[k] = r.sliding_shares();
  }
  return row;
}

}  // namespace

std::vector<std::string> demo_render_sets(const DemoSpec& spec, double run_duration) {
  // Grains and contact-network frames (ParaView), `frames` of them frame_interval apart at the
  // end of the shortest run, at the same simulated times in every run; longer runs stop writing there.
  std::ostringstream interval, from, until;
  interval.precision(10);
  from.precision(10);
  until.precision(10);
  interval << "output.vtk_interval=" << spec.frame_interval;
  // [D − (n + ½)Δ, D − ½Δ] holds n output times Δ apart (the run's very last instant is not one).
  from << "output.vtk_from=" << std::max(0.0, run_duration - spec.frame_interval * (spec.frames + 0.5));
  until << "output.vtk_until=" << run_duration - 0.5 * spec.frame_interval;
  return {interval.str(), from.str(), until.str(), "output.vtk_grains=true", "output.vtk_contacts=true"};
}

DemoRenderResult render_demo(const DemoSpec& spec, const std::string& dir, const std::vector<DemoPoint>& pts) {
  DemoRenderResult r;
  try {
    write_plot(spec, dir, pts);  // the plot needs no OpenGL window of its own beyond the chart's
    r.files.push_back(dir + "/plot.png");
  } catch (const std::exception& e) {
    r.note += std::string("plot not made: ") + e.what() + ". ";
  }
  const Frames fr = common_frames(pts);
  if (fr.count == 0) {
    r.note += "snapshots and movie not made: no run has grain frames (vtk/)";
    return r;
  }
  try {
    RenderOptions opt;
    opt.width = spec.panel_width;
    opt.height = spec.panel_height;
    opt.color = parse_color_by(spec.color);
    opt.annotate = false;  // one title, legend and clock for the figure, not one per panel
    opt.arrows_px = -1;    // and the arrows in a column of the figure's own
    opt.cutaway = spec.cutaway;
    GrainRenderer renderer(opt);
    const PanelFigure figure(spec, pts, fr.runs.size());
    std::vector<double> mu;
    for (const DemoPoint* p : fr.runs) mu.push_back(p->mu);
    MovieEncoder movie(dir + "/movie.mp4", figure.width(), figure.height(), double(spec.fps));
    std::vector<std::array<double, 3>> shares;
    double t = 0, theta = 0;
    RgbImage last;
    // The camera is fitted to the first picture drawn: the highest μ's last frame.
    render_row(renderer, fr, fr.count - 1, &shares, &t, &theta);
    for (std::size_t f = 0; f < fr.count; ++f) {
      const auto row = render_row(renderer, fr, f, &shares, &t, &theta);
      last = figure.compose(row, shares, mu, t, theta);
      movie.add(last);
    }
    movie.finish();
    write_png(last, dir + "/panels.png");  // the last common frame: the same t in every panel
    r.files.push_back(dir + "/panels.png");
    r.files.push_back(dir + "/movie.mp4");
    if (fr.runs.size() < pts.size()) r.note += "panels show only the runs that finished with frames. ";
  } catch (const std::exception& e) {
    r.note += std::string("snapshots and movie not made: ") + e.what();
  }
  return r;
}

#endif

}  // namespace chute
