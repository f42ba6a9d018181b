#pragma once
// Every file ChuteLab writes goes through write_atomic: the bytes go to a temporary next to the
// target (same folder, so the rename cannot cross file systems), are flushed to the disk, and
// the temporary is renamed over the target. On any failure the temporary is removed and the
// target is as it was: nothing is ever left half-written. A full disk (ENOSPC, EDQUOT, EFBIG)
// is a DiskFullError, which stops a run with its own exit code (5).
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace chute {

// An output path that cannot be used (a folder, an unknown extension, exists without --force).
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// The disk (or quota, or file-size limit) is full.
struct DiskFullError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The temporary write_atomic writes first: path + ".tmp" + this process's id (two processes
// writing one cache file never share a temporary).
std::string temporary_for(const std::string& path);

// write(tmp) writes the whole file at tmp; then tmp is synced and renamed to path. The folder
// of path is created when missing. Any exception from write, or a failed sync or rename,
// removes tmp; when the file system is full the exception is a DiskFullError naming path.
void write_atomic(const std::string& path, const std::function<void(const std::string& tmp)>& write);
void write_text_atomic(const std::string& path, const std::string& text);

// Refuses an output path before anything runs: a folder, a name whose extension is not among
// exts (when exts is not empty; compared case-insensitively, with the dot), an existing file
// without force, a folder that does not exist and cannot be created or is not writable.
void check_output_file(const std::string& path, bool force, const std::vector<std::string>& exts);

// The extension of path, lower case, with its dot ("" when none).
std::string extension_of(const std::string& path);

// Cache files (bases, benchmark states) are named by a hash of their recipe (model/
// stable_hash.hpp); the recipe itself is kept next to the file (FILE.key) and compared when the
// file is reused, so two recipes never share a file even if their hashes met.
void write_cache_key(const std::string& file, const std::string& key);
bool cache_key_matches(const std::string& file, const std::string& key);

// Whether errno (or the text of an error) says the disk is full.
bool is_disk_full_errno(int e);
bool is_disk_full_space(const std::string& dir);  // statvfs: no block left for us

}  // namespace chute
