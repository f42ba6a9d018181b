// libFuzzer target: the state-file reader behind `initial_state` (io/state_file read_state),
// which reads files from elsewhere and so has no seal in front of libhdf5. Any outcome but a
// state or an H5Error / runtime_error with a message is a bug (in ChuteLab or in libhdf5:
// see docs/reliability.md for what was found).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "io/state_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = [] {
    const char* dir = std::getenv("CHUTELAB_FUZZ_TMP");
    return std::string(dir && *dir ? dir : "/tmp") + "/chutelab-fuzz-state-" + std::to_string(::getpid()) + ".h5";
  }();
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  try {
    chute::StateMeta meta;
    (void)chute::read_state(path, &meta);
  } catch (const std::runtime_error&) {  // H5Error and the validation's messages
  }
  return 0;
}
