#include "run/install_paths.hpp"

#include <filesystem>

namespace chute {

namespace fs = std::filesystem;

std::string scenes_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const fs::path& p : {exe.parent_path() / "../scenes", exe.parent_path() / "../share/chutelab/scenes"})
      if (fs::exists(p / "quick.toml")) return fs::canonical(p).string();
  }
  return std::string(CHUTELAB_SOURCE_DIR) + "/scenes";
}

std::string bench_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    for (const fs::path& p : {exe.parent_path() / "../bench", exe.parent_path() / "../share/chutelab/bench"})
      if (fs::exists(p / "lammps.in")) return fs::canonical(p).string();
  return std::string(CHUTELAB_SOURCE_DIR) + "/bench";
}

std::string source_dir() { return CHUTELAB_SOURCE_DIR; }

}  // namespace chute
