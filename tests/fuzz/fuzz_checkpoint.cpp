// libFuzzer target: the checkpoint reader exactly as `chutelab run --resume` uses it (seal
// check, then HDF5, then the state's and run record's validation, then the observers'
// archives). Any outcome but a checkpoint or a CheckpointError is a bug.
// An input starting with "SEAL" is sealed by the harness (the rest of it, with a valid CRC):
// that explores what lies behind the seal, which damaged files never reach.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/file_seal.hpp"
#include "measure/observer.hpp"

namespace {
// Reads every array an observer saved, the way an observer's load() would.
struct AnyObserver : chute::Observer {
  std::string nm;
  explicit AnyObserver(std::string n) : nm(std::move(n)) {}
  const char* name() const override { return nm.c_str(); }
  std::int64_t interval() const override { return 1; }
  void observe(const chute::Snapshot&) override {}
  void load(const chute::Archive& a) override {
    for (const char* k : {"samples", "series/sum_z", "sum"})
      if (a.has(k)) (void)a.get(k);
  }
};

std::string scratch_path() {
  const char* dir = std::getenv("CHUTELAB_FUZZ_TMP");
  return std::string(dir && *dir ? dir : "/tmp") + "/chutelab-fuzz-ckpt-" + std::to_string(::getpid()) + ".h5";
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = scratch_path();
  const bool seal = size >= 4 && std::memcmp(data, "SEAL", 4) == 0;
  if (seal) {
    data += 4;
    size -= 4;
  }
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  if (seal) chute::seal_file(path);
  try {
    chute::CheckpointReader r(path);
    std::vector<AnyObserver> obs;
    for (const auto& n : r.observer_names()) obs.emplace_back(n);
    std::vector<chute::Checkpointable*> ptrs;
    for (auto& o : obs) ptrs.push_back(&o);
    r.load_all(ptrs);
  } catch (const chute::CheckpointError&) {
  }
  return 0;
}
