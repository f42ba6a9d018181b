#pragma once
// MP4 movies: frames piped as raw RGB to ffmpeg (libx264, yuv420p); nothing touches the disk
// but the movie, which appears under its name only once complete.
#include <string>
#include <sys/types.h>

#include "image.hpp"

namespace chute {

class MovieEncoder {
 public:
  // Starts ffmpeg for frames of width x height at fps frames per second (RenderError if it
  // cannot be started).
  MovieEncoder(const std::string& path, int width, int height, double fps);
  ~MovieEncoder();  // without finish(): stops ffmpeg and removes the partial movie
  MovieEncoder(const MovieEncoder&) = delete;
  MovieEncoder& operator=(const MovieEncoder&) = delete;

  void add(const RgbImage& frame);  // must have the size given at construction
  void finish();                    // waits for ffmpeg; RenderError if it failed
  int frames() const { return frames_; }

 private:
  void stop();
  std::string path_, tmp_;
  int width_, height_;
  int fd_ = -1;
  pid_t pid_ = -1;
  int frames_ = 0;
};

}  // namespace chute
