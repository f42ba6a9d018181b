#pragma once
// What a checkpoint saves besides the engine state: anything that accumulates over a run (the
// observers' accumulators, time series, ...), as named arrays of doubles. Declared below both
// the measuring code that implements it and the files (io/checkpoint, io/archive_h5) that
// store it, so neither depends on the other.
#include <string>
#include <vector>

namespace chute {

// A store of named arrays (io/ implements it over an HDF5 group).
struct Archive {
  virtual ~Archive() = default;
  virtual void put(const std::string& name, const std::vector<double>& v) = 0;
  virtual std::vector<double> get(const std::string& name) const = 0;  // throws if missing
  virtual bool has(const std::string& name) const = 0;
};

class Checkpointable {
 public:
  virtual ~Checkpointable() = default;
  // Unique among what one checkpoint holds: the checkpoint prefixes the saved names with it.
  virtual const char* name() const = 0;
  // Everything needed to continue accumulating exactly (names local to this object).
  virtual void save(Archive& a) const {}
  virtual void load(const Archive& a) {}
};

}  // namespace chute
