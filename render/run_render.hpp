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

// Frame index (NNNNNN of vtk/grains_NNNNNN.vtu); -1 = the last frame.
// out "" = RUN/images/<color>_frame_NNNNNN.png (N: the frame; run snapshots are
// images/<color>_NNNNNN.png, N counting pictures). Returns the file written.
std::string render_run_frame(const std::string& run_dir, int index, const RenderOptions& opt,
                             const std::string& out);

// Every frame in order into an MP4 at fps. For velocity colouring without a given range, the
// colour bar's top is the largest speed of the last frame, so colours mean the same in every
// frame. Returns the number of frames.
int render_run_movie(const std::string& run_dir, RenderOptions opt, const std::string& movie, double fps,
                     const std::function<void(int, int)>& progress = {});

}  // namespace chute
