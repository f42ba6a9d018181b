#pragma once
// Pictures and movies of a finished (or running) run, from its vtk/ series, read back with
// VTK's readers: what `chutelab render` does.
#include <functional>
#include <stdexcept>
#include <string>

#include "grain_renderer.hpp"

namespace chute {

// Bad requests (no series, no such frame): the command answers with exit code 2.
struct RenderRequestError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The picture render writes without --out: <run folder name>_<color>_frame_NNNNNN.png in the
// current folder (never inside the run folder, which is input here).
std::string default_frame_picture(const std::string& run_dir, ColorBy color, int index);
// The file render_run_frame writes for these arguments (RenderRequestError: no such frame).
std::string frame_picture(const std::string& run_dir, int index, const RenderOptions& opt, const std::string& out);
// Frame index (NNNNNN of vtk/grains_NNNNNN.vtu); -1 = the last frame. out "" =
// default_frame_picture; its extension chooses PNG or JPEG. Returns the file written.
std::string render_run_frame(const std::string& run_dir, int index, const RenderOptions& opt,
                             const std::string& out);

// Every frame in order into an MP4 at fps. For velocity colouring without a given range, the
// colour bar's top is the largest speed of the last frame, so colours mean the same in every
// frame. Returns the number of frames.
int render_run_movie(const std::string& run_dir, RenderOptions opt, const std::string& movie, double fps,
                     const std::function<void(int, int)>& progress = {});

}  // namespace chute
