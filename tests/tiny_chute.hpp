#pragma once
// The tests' tiny soft chute, defined once for every test that runs a flow: a 6 × 6 d base,
// k_n = 5.6e3 mg/d (k0/1000), seed 3; its height h (3 d: 108 flowing grains), the contact-time
// resolution n_c (dt = t_c / n_c) and what else each test needs (TOML tables after [time]).
// And a fresh folder per test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>

namespace chute::testing {

inline std::string tiny_chute(double h, const std::string& rest, int n_c = 25) {
  std::ostringstream o;
  o << "seed = 3\n[box]\nlx = 6.0\nly = 6.0\nh = " << h << "\n[contact]\nk_n = 5.6e3\n[time]\nn_c = " << n_c << "\n"
    << rest << "\n";
  return o.str();
}

// The run and sweep tests' chute: H = 3 d, dt = t_c/20, on its own base poured 5 d deep; then `rest`.
inline std::string tiny_poured_chute(const std::string& rest) {
  return tiny_chute(3.0, "[base]\npack_height = 5.0\n" + rest, 20);
}

// An empty folder named after the running test, removed with it.
struct TestFolder {
  std::filesystem::path dir;
  TestFolder() {
    dir = std::filesystem::temp_directory_path() /
          ("chutelab-test-" + std::to_string(::getpid()) + "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~TestFolder() { std::filesystem::remove_all(dir); }
};

}  // namespace chute::testing
