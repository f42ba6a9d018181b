#include "movie_encoder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "render_error.hpp"

extern char** environ;

namespace chute {

namespace fs = std::filesystem;

MovieEncoder::MovieEncoder(const std::string& path, int width, int height, double fps)
    : path_(path), tmp_(path + ".part"), width_(width), height_(height) {
  if (!(fps > 0)) throw RenderError("movie frame rate must be positive");
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::string rate = std::to_string(fps);
  // yuv420p (playable everywhere) needs even sizes: pad by one pixel where needed.
  std::vector<std::string> args = {"ffmpeg", "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size, "-framerate", rate,
                                   "-i", "pipe:0", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   "-c:v", "libx264", "-preset", "veryfast", "-crf", "18",
                                   "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", tmp_};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int fds[2];
  if (::pipe(fds) != 0) throw RenderError(std::string("cannot create a pipe to ffmpeg: ") + std::strerror(errno));
  ::fcntl(fds[1], F_SETFD, FD_CLOEXEC);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  posix_spawn_file_actions_addclose(&fa, fds[1]);
  const int rc = posix_spawnp(&pid_, "ffmpeg", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    pid_ = -1;
    throw RenderError(std::string("cannot start ffmpeg (install the ffmpeg package): ") + std::strerror(rc));
  }
  fd_ = fds[1];
}

MovieEncoder::~MovieEncoder() {
  if (pid_ > 0) {
    stop();
    std::error_code ec;
    fs::remove(tmp_, ec);
  }
}

void MovieEncoder::add(const RgbImage& f) {
  if (f.width != width_ || f.height != height_)
    throw RenderError("movie frame is " + std::to_string(f.width) + "x" + std::to_string(f.height) + ", expected " +
                      std::to_string(width_) + "x" + std::to_string(height_));
  if (fd_ < 0) throw RenderError("movie encoder already finished");
  // A dead ffmpeg must surface as an error here, not as SIGPIPE killing the program.
  struct sigaction ign {}, old {};
  ign.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ign, &old);
  const std::uint8_t* p = f.rgb.data();
  std::size_t left = f.rgb.size();
  while (left > 0) {
    const ssize_t w = ::write(fd_, p, left);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      ::sigaction(SIGPIPE, &old, nullptr);
      throw RenderError("ffmpeg stopped accepting frames (see its message above)");
    }
    p += w;
    left -= std::size_t(w);
  }
  ::sigaction(SIGPIPE, &old, nullptr);
  ++frames_;
}

void MovieEncoder::stop() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
}

void MovieEncoder::finish() {
  if (pid_ <= 0) throw RenderError("movie encoder already finished");
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  std::error_code ec;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || frames_ == 0) {
    fs::remove(tmp_, ec);
    throw RenderError(frames_ == 0 ? "movie has no frames" : "ffmpeg failed to encode '" + path_ + "'");
  }
  fs::rename(tmp_, path_);
}

}  // namespace chute
