#pragma once
// Reads a file from elsewhere in a forked child first, so that a crash inside libhdf5 on a
// malformed file becomes an error message instead of the end of the program. libhdf5 1.10
// reads out of bounds on some malformed attribute messages (found by tests/fuzz/fuzz_state,
// docs/reliability.md); the child takes that risk, the parent reads only a file the child
// read to the end without failing.
#include <functional>
#include <stdexcept>
#include <string>

namespace chute {

struct GuardedReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Runs read() in a child process. Returns when it finished without an exception; otherwise
// throws GuardedReadError with the exception's message, or saying that the HDF5 library
// crashed on path. read() must not need anything the child would have to hand back.
// A file this process already probed successfully, or wrote itself (trust_file), and that has
// not changed since (same size and modification time) is not probed again: forking while
// another thread is inside libhdf5 (the demo runs two chutes in threads) hands the child a
// locked HDF5 mutex, and the child then waits forever.
void probe_read(const std::string& path, const std::function<void()>& read);

// Marks path, as it is now, as safe to read without a probe (this process wrote it).
void trust_file(const std::string& path);

}  // namespace chute
