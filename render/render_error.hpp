#pragma once
// Any failure of the render/ layer: off-screen OpenGL, files it reads or writes, ffmpeg.
#include <stdexcept>

namespace chute {

struct RenderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A file given to read that is not what it should be (a truncated .vtu): bad input, exit 2.
struct RenderInputError : RenderError {
  using RenderError::RenderError;
};

}  // namespace chute
