#include "io/run_folder.hpp"

#include <sys/statvfs.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace chute {

namespace fs = std::filesystem;

namespace {
// A name no other thread or process uses at the same time (runs of the demo start in threads).
std::string probe_name(const char* stem) {
  static std::atomic<unsigned> next{0};
  return std::string(stem) + std::to_string(::getpid()) + "-" + std::to_string(next.fetch_add(1));
}

// The nearest folder of dir that exists ("." for a relative path with none).
fs::path nearest_existing(const fs::path& dir) {
  std::error_code ec;
  fs::path p = dir;
  while (!p.empty() && !fs::exists(p, ec)) p = p.parent_path();
  return p.empty() ? fs::path(".") : p;
}

// Writable, with some room left: write and remove a probe file (this also catches a file-size
// limit or a quota that statvfs does not show).
void probe_writable(const std::string& where, const std::string& dir) {
  const std::string probe = where + "/" + probe_name(".chutelab-write-probe");
  std::error_code ec;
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
}

void check_space(const std::string& where, const std::string& dir, std::uint64_t bytes_needed) {
  struct statvfs vfs {};
  if (bytes_needed > 0 && ::statvfs(where.c_str(), &vfs) == 0) {
    const double avail = double(vfs.f_bavail) * double(vfs.f_frsize);
    if (avail < double(bytes_needed))
      throw RunFolderError("run folder '" + dir + "' has " + std::to_string(avail / 1e6) +
                           " MB free; the run needs about " + std::to_string(double(bytes_needed) / 1e6) +
                           " MB (final state and checkpoints)");
  }
}
}  // namespace

void check_run_folder(const std::string& dir, bool force, std::uint64_t bytes_needed) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw RunFolderError("output '" + dir + "' exists and is not a folder");
    if (!fs::is_empty(dir, ec) && !force)
      throw RunFolderError("run folder '" + dir + "' already exists; use --force to overwrite it or --out to choose another");
    check_output_space(dir, bytes_needed);
    return;
  }
  // Not there yet: the folder it would be made in must be a folder where one can be made.
  const fs::path parent = nearest_existing(fs::path(dir).parent_path());
  if (!fs::is_directory(parent, ec))
    throw RunFolderError("cannot create run folder '" + dir + "': '" + parent.string() + "' is not a folder");
  const fs::path trial = parent / probe_name(".chutelab-mkdir-probe");
  if (!fs::create_directory(trial, ec))
    throw RunFolderError("cannot create run folder '" + dir + "': " + ec.message());
  fs::remove(trial, ec);
  probe_writable(parent.string(), dir);
  check_space(parent.string(), dir, bytes_needed);
}

void prepare_run_folder(const std::string& dir, bool force, std::uint64_t bytes_needed) {
  check_run_folder(dir, force, bytes_needed);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RunFolderError("cannot create run folder '" + dir + "': " + ec.message());
}

void check_output_space(const std::string& dir, std::uint64_t bytes_needed) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw RunFolderError("run folder '" + dir + "' is not a folder");
  probe_writable(dir, dir);
  check_space(dir, dir, bytes_needed);
}

void write_state_atomic(const std::string& path, const EngineState& s, const StateMeta& meta) {
  write_atomic(path, [&](const std::string& tmp) { write_state(tmp, s, meta); });
}

}  // namespace chute
