// Files from elsewhere are read in a child process first: an exception there is an error
// message here, a crash there (libhdf5 on a malformed file) is an error message too.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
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
const std::string kCrashes = std::string(test_paths::source_dir) + "/tests/fuzz/known_libhdf5_crashes/";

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
  const std::string good = std::string(test_paths::source_dir) + "/tests/fuzz/corpus_state/friction-state.h5";
  std::string bytes = read_file(good);
  ASSERT_GT(bytes.size(), 1000u) << good;
  write_file(dir + "/half.h5", bytes.substr(0, bytes.size() / 2));
  write_file(dir + "/scene.toml", "initial_state = \"half.h5\"\n[box]\nlx = 6.0\nly = 6.0\n");
  std::string out;
  EXPECT_EQ(run_cli({"run", dir + "/scene.toml", "-o", dir + "/run", "-q"}, &out), 2) << out;
  EXPECT_NE(out.find("initial_state: cannot read '" + dir + "/half.h5'"), std::string::npos) << out;
  fs::remove_all(dir);
}

// A file probed once (or written by this process) is not probed again while it is unchanged:
// the demo's two runs in threads then never fork while the other is inside libhdf5.
TEST(GuardedRead, AnUnchangedFileIsProbedOnceAChangedOneAgain) {
  const fs::path d = fresh_dir("guarded-once");
  const std::string f = (d / "base.h5").string();
  std::ofstream(f) << "abc";
  const auto refuse = [] { throw std::runtime_error("probed again"); };
  EXPECT_THROW(probe_read(f, refuse), GuardedReadError);  // a failed probe is not remembered
  EXPECT_THROW(probe_read(f, refuse), GuardedReadError);
  EXPECT_NO_THROW(probe_read(f, [] {}));
  EXPECT_NO_THROW(probe_read(f, refuse));  // the same file: not probed again
  std::ofstream(f) << "abcd";              // changed (size): probed again
  EXPECT_THROW(probe_read(f, refuse), GuardedReadError);
  const std::string g = (d / "ours.h5").string();
  std::ofstream(g) << "written here";
  trust_file(g);
  EXPECT_NO_THROW(probe_read(g, refuse));
  fs::remove_all(d);
}

}  // namespace
}  // namespace chute
