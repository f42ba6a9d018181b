#include "run_render.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <vtkDataArray.h>
#include <vtkPointData.h>

#include "image.hpp"
#include "movie_encoder.hpp"
#include "vtk_series.hpp"

namespace chute {

namespace fs = std::filesystem;

namespace {

std::vector<SeriesFrame> grain_frames(const std::string& run_dir) {
  if (!fs::is_directory(run_dir)) throw RenderRequestError("no run folder '" + run_dir + "'");
  std::vector<SeriesFrame> out;
  for (auto& f : read_series(run_dir))
    if (!f.grains.empty()) out.push_back(f);
  if (out.empty())
    throw RenderRequestError("run folder '" + run_dir +
                             "' has no grain frames (vtk/grains_*.vtu); run with output.vtk_interval > 0 "
                             "and output.vtk_grains = true");
  return out;
}

double largest_speed(vtkUnstructuredGrid* g) {
  vtkDataArray* v = g->GetPointData()->GetArray("velocity");
  vtkDataArray* fixed = g->GetPointData()->GetArray("fixed");
  double m = 0;
  for (vtkIdType k = 0; v && k < v->GetNumberOfTuples(); ++k) {
    if (fixed && fixed->GetTuple1(k)) continue;
    const double* t = v->GetTuple3(k);
    m = std::max(m, std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]));
  }
  return m;
}

}  // namespace

std::string default_frame_picture(const std::string& run_dir, ColorBy color, int index) {
  // In the current folder, not the run's: an input folder is never written unless asked.
  std::string run = std::filesystem::path(run_dir).lexically_normal().filename().string();
  if (run.empty() || run == "." || run == "..")
    run = std::filesystem::absolute(run_dir).lexically_normal().parent_path().filename().string();
  char name[160];
  std::snprintf(name, sizeof name, "%s_%s_frame_%06d.png", run.c_str(), to_string(color), index);
  return name;
}

namespace {
const SeriesFrame& find_frame(const std::vector<SeriesFrame>& frames, const std::string& run_dir, int index) {
  if (index < 0) return frames.back();
  for (const auto& c : frames)
    if (c.index == index) return c;
  throw RenderRequestError("run folder '" + run_dir + "' has no frame " + std::to_string(index) + " (frames " +
                           std::to_string(frames.front().index) + " to " + std::to_string(frames.back().index) + ")");
}
}  // namespace

std::string frame_picture(const std::string& run_dir, int index, const RenderOptions& opt, const std::string& out) {
  if (!out.empty()) return out;
  return default_frame_picture(run_dir, opt.color, find_frame(grain_frames(run_dir), run_dir, index).index);
}

std::string render_run_frame(const std::string& run_dir, int index, const RenderOptions& opt,
                             const std::string& out) {
  const auto frames = grain_frames(run_dir);
  const SeriesFrame& f = find_frame(frames, run_dir, index);
  auto grid = read_vtu(run_dir + "/" + f.grains);
  GrainRenderer r(opt);
  const std::string path = out.empty() ? default_frame_picture(run_dir, opt.color, f.index) : out;
  write_picture(r.render(grid), path);
  return path;
}

int render_run_movie(const std::string& run_dir, RenderOptions opt, const std::string& movie, double fps,
                     const std::function<void(int, int)>& progress) {
  const auto frames = grain_frames(run_dir);
  if (opt.color == ColorBy::Velocity && opt.velocity_max <= 0) {
    opt.velocity_max = largest_speed(read_vtu(run_dir + "/" + frames.back().grains));
    if (!(opt.velocity_max > 0)) opt.velocity_max = 1.0;
  }
  GrainRenderer r(opt);
  MovieEncoder enc(movie, opt.width, opt.height, fps);
  int k = 0;
  for (const auto& f : frames) {
    enc.add(r.render(read_vtu(run_dir + "/" + f.grains)));
    if (progress) progress(++k, int(frames.size()));
  }
  enc.finish();
  return enc.frames();
}

}  // namespace chute
