#pragma once
#include "test_paths.hpp"
// Shared by the sweep tests: a temporary folder, the tiny chute and its fidelity, file helpers.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace chute::sweep_test {

namespace fs = std::filesystem;

struct Tmp {
  fs::path dir;
  Tmp() {
    dir = fs::temp_directory_path() / ("chutelab-sweep-" + std::to_string(::getpid()) + "-" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Tmp() { fs::remove_all(dir); }
};

// The tiny chute of the run tests: 108 flowing grains, 3 time units in all.
inline const char* kTinyScene = R"(seed = 3
[box]
lx = 6.0
ly = 6.0
h = 3.0
[contact]
k_n = 5.6e3
[time]
n_c = 20
[base]
pack_height = 5.0
[flow]
theta_deg = 28.0
)";

// Its fidelity: what the presets would make of it, at test size.
inline const char* kTinyFidelity = R"([fidelity]
preset = "preview"
k_n = 5.6e3
n_c = 20
lx = 6.0
ly = 6.0
erase_duration = 1.0
relax_duration = 1.0
measure_duration = 1.0
)";

inline void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

inline std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline int sh(const std::string& cmd, std::string* out = nullptr) {
  const std::string log = (fs::temp_directory_path() / ("chutelab-sweep-out-" + std::to_string(::getpid()))).string();
  const int rc = std::system((cmd + " > " + log + " 2>&1").c_str());
  if (out) *out = read(log);
  fs::remove(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

inline std::string chutelab() { return test_paths::binary; }

}  // namespace chute::sweep_test
