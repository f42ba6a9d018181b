#include "io/run_folder.hpp"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace chute {

namespace fs = std::filesystem;

void prepare_run_folder(const std::string& dir, bool force, std::uint64_t bytes_needed) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw RunFolderError("output '" + dir + "' exists and is not a folder");
    if (!fs::is_empty(dir, ec) && !force)
      throw RunFolderError("run folder '" + dir + "' already exists; use --force to overwrite it or --out to choose another");
  }
  fs::create_directories(dir, ec);
  if (ec) throw RunFolderError("cannot create run folder '" + dir + "': " + ec.message());
  check_output_space(dir, bytes_needed);
}

void check_output_space(const std::string& dir, std::uint64_t bytes_needed) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw RunFolderError("run folder '" + dir + "' is not a folder");
  // Writable, and with some room left: write and remove a probe file (this also catches a
  // file-size limit or quota that statvfs does not show).
  const std::string probe = dir + "/.write-probe";
  {
    std::ofstream f(probe, std::ios::binary);
    std::string block(1 << 16, '\0');
    f.write(block.data(), block.size());
    f.flush();
    if (!f) {
      fs::remove(probe, ec);
      throw RunFolderError("run folder '" + dir + "' is not writable (or the disk is full)");
    }
  }
  fs::remove(probe, ec);
  struct statvfs vfs {};
  if (bytes_needed > 0 && ::statvfs(dir.c_str(), &vfs) == 0) {
    const double avail = double(vfs.f_bavail) * double(vfs.f_frsize);
    if (avail < double(bytes_needed))
      throw RunFolderError("run folder '" + dir + "' has " + std::to_string(avail / 1e6) +
                           " MB free; the run needs about " + std::to_string(double(bytes_needed) / 1e6) +
                           " MB (final state and checkpoints)");
  }
}

static void fsync_path(const std::string& p) {
  const int fd = ::open(p.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

void write_text_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    f.flush();
    if (!f) throw std::runtime_error("cannot write '" + tmp + "'");
  }
  fsync_path(tmp);
  fs::rename(tmp, path);
}

void write_state_atomic(const std::string& path, const EngineState& s, const StateMeta& meta) {
  const std::string tmp = path + ".tmp";
  try {
    write_state(tmp, s, meta);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  fsync_path(tmp);
  fs::rename(tmp, path);
}

}  // namespace chute
