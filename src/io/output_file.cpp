#include "io/output_file.hpp"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace chute {

namespace fs = std::filesystem;

namespace {

// fsync(2) of a file; returns errno (0 when done).
int sync_file(const std::string& p) {
  const int fd = ::open(p.c_str(), O_RDONLY);
  if (fd < 0) return errno;
  const int rc = ::fsync(fd);
  const int e = rc == 0 ? 0 : errno;
  ::close(fd);
  return e;
}

std::string folder_of(const std::string& path) {
  const fs::path p(path);
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

[[noreturn]] void fail(const std::string& path, const std::string& why, bool full) {
  if (full) throw DiskFullError("the disk is full: cannot write '" + path + "' (" + why + ")");
  throw std::runtime_error("cannot write '" + path + "': " + why);
}

}  // namespace

bool is_disk_full_errno(int e) { return e == ENOSPC || e == EDQUOT || e == EFBIG; }

bool is_disk_full_space(const std::string& dir) {
  struct statvfs v {};
  return ::statvfs(dir.c_str(), &v) == 0 && v.f_bavail == 0;
}

std::string temporary_for(const std::string& path) { return path + ".tmp" + std::to_string(::getpid()); }

std::string extension_of(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

void write_atomic(const std::string& path, const std::function<void(const std::string& tmp)>& write) {
  const std::string dir = folder_of(path), tmp = temporary_for(path);
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw OutputError("output '" + path + "' is a folder; allowed: a file name");
  fs::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create the folder '" + dir + "' of '" + path + "': " + ec.message());
  auto cleanup = [&] { fs::remove(tmp, ec); };
  try {
    errno = 0;
    write(tmp);
  } catch (const DiskFullError&) {
    cleanup();
    throw;
  } catch (const std::exception& e) {
    // Writers (HDF5, VTK, stdio) report a full disk in their own words; errno and the free
    // space (looked at before the temporary's blocks are given back) tell it from a bad file.
    const bool full = is_disk_full_errno(errno) || is_disk_full_space(dir);
    cleanup();
    if (full) fail(path, e.what(), true);
    throw;
  } catch (...) {
    cleanup();
    throw;
  }
  if (const int e = sync_file(tmp)) {
    cleanup();
    fail(path, std::strerror(e), is_disk_full_errno(e));
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    cleanup();
    fail(path, ec.message(), false);
  }
  // The rename itself reaches the disk with the folder's entry.
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

void write_text_atomic(const std::string& path, const std::string& text) {
  write_atomic(path, [&](const std::string& tmp) {
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) fail(path, std::strerror(errno), is_disk_full_errno(errno));
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0;
    const int err = errno;
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed) fail(path, std::strerror(ok ? errno : err), is_disk_full_errno(ok ? errno : err));
  });
}

void write_cache_key(const std::string& file, const std::string& key) { write_text_atomic(file + ".key", key); }

bool cache_key_matches(const std::string& file, const std::string& key) {
  FILE* f = std::fopen((file + ".key").c_str(), "rb");
  if (!f) return false;
  std::string text;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  std::fclose(f);
  return text == key;
}

void check_output_file(const std::string& path, bool force, const std::vector<std::string>& exts) {
  std::error_code ec;
  if (path.empty()) throw OutputError("an empty output file name; allowed: a file name");
  if (fs::is_directory(path, ec) || path.back() == '/')
    throw OutputError("output '" + path + "' is a folder; allowed: a file name" +
                      (exts.empty() ? std::string() : " ending in " + exts.front()));
  if (!exts.empty() && std::find(exts.begin(), exts.end(), extension_of(path)) == exts.end()) {
    std::string list;
    for (auto& e : exts) list += (list.empty() ? "" : ", ") + e;
    throw OutputError("output '" + path + "' has the extension '" + fs::path(path).extension().string() +
                      "'; allowed: " + list);
  }
  if (fs::exists(path, ec) && !force)
    throw OutputError("output '" + path + "' exists; use --force to overwrite it");
  // The nearest folder that exists must be a writable folder (the rest is made on writing).
  fs::path p = fs::path(folder_of(path));
  while (!p.empty() && !fs::exists(p, ec)) p = p.parent_path();
  if (p.empty()) p = ".";
  if (!fs::is_directory(p, ec))
    throw OutputError("cannot write '" + path + "': '" + p.string() + "' is not a folder");
  if (::access(p.c_str(), W_OK) != 0)
    throw OutputError("cannot write '" + path + "': the folder '" + p.string() + "' is not writable");
}

}  // namespace chute
