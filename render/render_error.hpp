#pragma once
// Any failure of the render/ layer: off-screen OpenGL, files it reads or writes, ffmpeg.
#include <stdexcept>

namespace chute {

struct RenderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace chute
