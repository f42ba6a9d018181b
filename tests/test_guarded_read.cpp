// Files from elsewhere are read in a child process first: an exception there is an error
// message here, a crash there (libhdf5 on a malformed file) is an error message too.
#include <gtest/gtest.h>

#include <csignal>
#include <stdexcept>
#include <string>

#include "io/guarded_read.hpp"
#include "io/state_file.hpp"
#include "run_util.hpp"

namespace chute {
namespace {

using namespace testing_util;

// Inputs on which libhdf5 1.10.8 reads out of bounds while decoding an attribute message
// (found by tests/fuzz/fuzz_state); a fixed libhdf5 refuses them with an ordinary error.
const std::string kCrashes = std::string(CHUTELAB_SOURCE_DIR) + "/tests/fuzz/known_libhdf5_crashes/";

std::string guarded_error(const std::function<void()>& f) {
  try {
    probe_read("the file", f);
  } catch (const GuardedReadError& e) {
    return e.what();
  }
  return "";
}

TEST(GuardedRead, PassesSuccessAndMessagesThrough) {
  EXPECT_EQ(guarded_error([] {}), "");
  EXPECT_EQ(guarded_error([] { throw std::runtime_error("no grains in it"); }), "no grains in it");
}

TEST(GuardedRead, ACrashInTheChildIsAnError) {
  const std::string why = guarded_error([] { std::raise(SIGSEGV); });
  EXPECT_NE(why.find("the HDF5 library crashed reading it"), std::string::npos) << why;
}

TEST(GuardedRead, MalformedHdf5FilesDoNotEndTheProgram) {
  // The overflow file is always refused. The segv file makes libhdf5 read freed or garbage
  // memory: depending on what that memory holds it crashes the reader (caught: an error) or
  // decodes to values our own checks accept. Either way this process must go on.
  const std::string over = guarded_error([&] { (void)read_state(kCrashes + "attr-decode-overflow.h5"); });
  EXPECT_NE(over, "") << "attr-decode-overflow.h5 was read as a valid state";
  const std::string segv = guarded_error([&] { (void)read_state(kCrashes + "attr-decode-segv.h5"); });
  std::printf("attr-decode-overflow.h5: %s\nattr-decode-segv.h5: %s\n", over.c_str(),
              segv.empty() ? "read (libhdf5 did not crash this time)" : segv.c_str());
  SUCCEED() << "still running after both";
}

TEST(GuardedRead, InitialStateThatCrashesLibhdf5IsBadInput) {
  const std::string dir = fresh_dir("guarded");
  write_file(dir + "/scene.toml", "initial_state = \"" + kCrashes + "attr-decode-segv.h5\"\n[box]\nlx = 6.0\nly = 6.0\n");
  std::string out;
  EXPECT_EQ(run_cli({"run", dir + "/scene.toml", "-o", dir + "/run", "-q"}, &out), 2) << out;
  EXPECT_NE(out.find("initial_state: cannot read"), std::string::npos) << out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace chute
