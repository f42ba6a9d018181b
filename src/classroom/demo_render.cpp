// The demo's pictures, from the runs' VTK frames, through render/ (VTK, off-screen OpenGL):
// one renderer for every panel, so camera, colours and legend are the same in each; panels are
// laid side by side in μ order. Without render/ in the build the demo makes its numbers, table
// and summary only, and says so.
#include "classroom/demo_render.hpp"

#if __has_include("grain_renderer.hpp") && __has_include("movie_encoder.hpp") && __has_include("charts.hpp")
#define CHUTELAB_DEMO_PICTURES 1
#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <sstream>

#include "charts.hpp"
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

// Panels left to right on one picture (all the same size).
RgbImage side_by_side(const std::vector<RgbImage>& panels) {
  RgbImage out;
  if (panels.empty()) return out;
  out.height = panels.front().height;
  for (const auto& p : panels) out.width += p.width;
  out.rgb.assign(std::size_t(out.width) * out.height * 3, 255);
  int x0 = 0;
  for (const auto& p : panels) {
    for (int y = 0; y < std::min(p.height, out.height); ++y)
      std::memcpy(&out.rgb[3 * (std::size_t(y) * out.width + x0)], p.at(0, y), std::size_t(p.width) * 3);
    x0 += p.width;
  }
  return out;
}

Panel versus_mu(const std::vector<DemoPoint>& pts, Measured DemoPoint::*q, const std::string& y_title) {
  Panel p;
  p.x_title = "grain friction μ";
  p.y_title = y_title;
  Curve c;
  c.points = true;
  c.colour = curve_colour(0);
  for (const auto& d : pts) {
    if (d.rc != 0) continue;
    const Measured m = d.*q;
    c.x.push_back(d.mu);
    c.y.push_back(m.v);
    const double e = std::isfinite(m.err) ? m.err : 0.0;
    c.lo.push_back(m.v - e);
    c.hi.push_back(m.v + e);
  }
  const std::vector<double> lo = c.lo, hi = c.hi;
  c.lo.clear();  // drawn as bars below, not as a band
  c.hi.clear();
  p.curves.push_back(c);
  // Error bars: one short vertical line per point (the band alone is faint with few points).
  for (std::size_t k = 0; k < c.x.size(); ++k) {
    Curve bar;
    bar.x = {c.x[k], c.x[k]};
    bar.y = {lo[k], hi[k]};
    bar.colour = c.colour;
    bar.width = 3.0f;
    p.curves.push_back(bar);
  }
  if (c.x.empty()) p.empty_note = "no finished run";
  return p;
}

}  // namespace

std::vector<std::string> demo_render_sets(const DemoSpec& spec, double run_duration) {
  // Grain frames only (their sliding state is counted from the contacts of the record step),
  // at the same simulated times in every run: the movie's frames line up across panels.
  std::ostringstream o;
  o.precision(10);
  // Frames fall at k·interval, k = 1, 2, …: frames + 1 intervals give `frames` frames before the
  // shortest run ends (its last instant is not an output time).
  o << "output.vtk_interval=" << run_duration / (std::max(1, spec.frames) + 1);
  return {o.str(), "output.vtk_grains=true", "output.vtk_contacts=false"};
}

DemoRenderResult render_demo(const DemoSpec& spec, const std::string& dir, const std::vector<DemoPoint>& pts) {
  DemoRenderResult r;
  std::vector<const DemoPoint*> ok;
  std::vector<std::vector<SeriesFrame>> series;
  for (const auto& p : pts) {
    if (p.rc != 0) continue;
    auto frames = read_series(p.dir);
    frames.erase(std::remove_if(frames.begin(), frames.end(), [](const SeriesFrame& f) { return f.grains.empty(); }),
                 frames.end());
    if (frames.empty()) continue;
    ok.push_back(&p);
    series.push_back(std::move(frames));
  }
  try {
    // The plot needs no OpenGL window of its own beyond the chart's; make it first.
    Figure fig;
    fig.title = spec.title + "\n" + "depth averages of the flowing layer against the grain friction μ (±1 standard error)";
    fig.columns = 2;
    fig.width = 1400;
    fig.height = 1000;
    fig.panels = {versus_mu(pts, &DemoPoint::vx, "⟨V_x⟩ / √(gd)"), versus_mu(pts, &DemoPoint::T, "⟨T⟩ / gd"),
                  versus_mu(pts, &DemoPoint::chi, "⟨χ⟩ (sliding contacts)"),
                  versus_mu(pts, &DemoPoint::zeta, "ζ = ⟨χ⟩⟨Z_c⟩")};
    write_figure(fig, dir + "/plot.png");
    r.files.push_back(dir + "/plot.png");
  } catch (const std::exception& e) {
    r.note += std::string("plot not made: ") + e.what() + ". ";
  }
  if (ok.empty()) {
    r.note += "snapshots and movie not made: no run has grain frames (vtk/)";
    return r;
  }
  try {
    RenderOptions opt;
    opt.width = spec.panel_width;
    opt.height = spec.panel_height;
    opt.color = parse_color_by(spec.color);
    GrainRenderer renderer(opt);
    // The camera is fitted to the first picture: the highest μ's last frame, the most dilated.
    std::vector<RgbImage> last(ok.size());
    for (std::size_t k = ok.size(); k-- > 0;) last[k] = renderer.render(read_vtu(ok[k]->dir + "/" + series[k].back().grains));
    write_png(side_by_side(last), dir + "/panels.png");
    r.files.push_back(dir + "/panels.png");
    std::size_t n = series.front().size();
    for (const auto& s : series) n = std::min(n, s.size());
    const RgbImage first = side_by_side(last);
    MovieEncoder movie(dir + "/movie.mp4", first.width, first.height, 4.0);
    for (std::size_t f = 0; f < n; ++f) {
      std::vector<RgbImage> row;
      for (std::size_t k = 0; k < ok.size(); ++k) row.push_back(renderer.render(read_vtu(ok[k]->dir + "/" + series[k][f].grains)));
      movie.add(side_by_side(row));
    }
    movie.finish();
    r.files.push_back(dir + "/movie.mp4");
    if (ok.size() < pts.size()) r.note += "panels show only the runs that finished with frames. ";
  } catch (const std::exception& e) {
    r.note += std::string("snapshots and movie not made: ") + e.what();
  }
  return r;
}

#endif

}  // namespace chute
