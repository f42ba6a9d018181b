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

// libhdf5 reads out of bounds on these: whether that crashes depends on the memory around the
// buffer (it always does under AddressSanitizer, in the sanitizer suite; sometimes in a plain
// build; sometimes the garbage even reads as a plausible state). Whatever happens, this process
// goes on and gets an answer.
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

TEST(GuardedRead, UnreadableInitialStateIsBadInputBeforeAnythingRuns) {
  // A state file cut in half: the child's error becomes the run's message, exit code 2.
  const std::string dir = fresh_dir("guarded");
  const std::string good = std::string(CHUTELAB_SOURCE_DIR) + "/tests/fuzz/corpus_state/friction-state.h5";
  std::string bytes = read_file(good);
  ASSERT_GT(bytes.size(), 1000u) << good;
  write_file(dir + "/half.h5", bytes.substr(0, bytes.size() / 2));
  write_file(dir + "/scene.toml", "initial_state = \"half.h5\"\n[box]\nlx = 6.0\nly = 6.0\n");
  std::string out;
  EXPECT_EQ(run_cli({"run", dir + "/scene.toml", "-o", dir + "/run", "-q"}, &out), 2) << out;
  EXPECT_NE(out.find("initial_state: cannot read '" + dir + "/half.h5'"), std::string::npos) << out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace chute
