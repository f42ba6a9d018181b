#pragma once
// Observers read snapshots; they never change the state. The run driver calls observe() at
// the observer's interval (with contacts recorded when it asks for them) and finish() once.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/snapshot.hpp"

namespace chute {

// Observers that accumulate (profiles, time series) save and restore their accumulators in
// checkpoints through this neutral interface (io/ implements it over HDF5).
struct Archive {
  virtual ~Archive() = default;
  virtual void put(const std::string& name, const std::vector<double>& v) = 0;
  virtual std::vector<double> get(const std::string& name) const = 0;  // throws if missing
  virtual bool has(const std::string& name) const = 0;
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual const char* name() const = 0;
  virtual std::int64_t interval() const = 0;  // steps between observations (> 0)
  virtual bool needs_contacts() const { return false; }
  virtual void observe(const Snapshot& s) = 0;
  // Called at the start of each stage (after θ is set), with a snapshot of that moment.
  virtual void stage_begin(const Snapshot& s) {}
  // Writes the observer's files and adds its results to summary.json.
  virtual void finish(const Snapshot& s, nlohmann::json& summary) {}
  // Checkpoint support: everything needed to continue accumulating exactly (names are
  // local to the observer; the checkpoint prefixes them with name()).
  virtual void save(Archive& a) const {}
  virtual void load(const Archive& a) {}
};

}  // namespace chute
