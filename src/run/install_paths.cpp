#include "run/install_paths.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace chute {

namespace fs = std::filesystem;

namespace {

fs::path self_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

// The shipped folder `name` holding `marker`: beside the build tree's binary (../NAME), under
// an installation's share/chutelab from bin/ or from the twin's libexec/chutelab/, else the
// source tree.
std::string shipped(const char* name, const char* marker) {
  const fs::path dir = self_dir();
  if (!dir.empty())
    for (const fs::path& p : {dir / ".." / name, dir / ".." / "share/chutelab" / name, dir / "../.." / "share/chutelab" / name})
      if (fs::exists(p / marker)) return fs::canonical(p).string();
  return std::string(CHUTELAB_SOURCE_DIR) + "/" + name;
}

}  // namespace

std::string scenes_dir() { return shipped("scenes", "quick.toml"); }
std::string bench_dir() { return shipped("bench", "lammps.in"); }
std::string source_dir() { return CHUTELAB_SOURCE_DIR; }

std::string kernel_build() { return CHUTELAB_KERNELS; }

int start_kernel_build(char** argv) {
  const char* want = std::getenv("CHUTELAB_KERNELS");
  const std::string w = want ? want : "auto";
  if (w != "auto" && w != "portable" && w != "x86-64-v4") {
    std::fprintf(stderr, "error: CHUTELAB_KERNELS: value \"%s\" is not known; allowed: auto, portable, x86-64-v4\n",
                 w.c_str());
    return 2;
  }
#if defined(CHUTELAB_TWIN)  // a portable build, installed with its x86-64-v4 twin at CHUTELAB_TWIN from bin/
  if (w == "portable") return 0;
  __builtin_cpu_init();
  const bool cpu_has = __builtin_cpu_supports("x86-64-v4");
  const fs::path dir = self_dir();
  const fs::path twin = dir.empty() ? fs::path() : dir / CHUTELAB_TWIN;
  const bool have_twin = !dir.empty() && ::access(twin.c_str(), X_OK) == 0;
  if (w == "x86-64-v4" && !(cpu_has && have_twin)) {
    std::fprintf(stderr, "error: CHUTELAB_KERNELS: value \"x86-64-v4\" cannot be honoured: %s; allowed: auto, portable%s\n",
                 !cpu_has ? "this CPU lacks AVX-512 (x86-64-v4)" : ("no " + twin.string()).c_str(),
                 cpu_has ? "" : " on this CPU");
    return 2;
  }
  if (cpu_has && have_twin) {
    ::execv(twin.c_str(), argv);
    std::fprintf(stderr, "error: could not start %s: %s\n", twin.c_str(), std::strerror(errno));
    return 2;
  }
  return 0;
#else
  if (w == "auto" || w == kernel_build()) return 0;
  if (w == "portable" && kernel_build() == "x86-64") return 0;
  std::fprintf(stderr,
               "error: CHUTELAB_KERNELS: value \"%s\" cannot be honoured: this binary's kernels are built for %s "
               "and it has no other build beside it; allowed: auto%s\n",
               w.c_str(), CHUTELAB_KERNELS, kernel_build() == "x86-64" ? ", portable" : "");
  return 2;
#endif
}

}  // namespace chute
