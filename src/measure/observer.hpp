#pragma once
// Observers read snapshots; they never change the state. The run driver calls observe() at
// the observer's interval (with contacts recorded when it asks for them) and finish() once.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/checkpointable.hpp"
#include "measure/snapshot.hpp"

namespace chute {

// Observers that accumulate (profiles, time series) save and restore their accumulators in
// checkpoints through Checkpointable (name(), save(), load(): engine/checkpointable.hpp).
class Observer : public Checkpointable {
 public:
  virtual std::int64_t interval() const = 0;  // steps between observations (> 0)
  virtual bool needs_contacts() const { return false; }
  virtual void observe(const Snapshot& s) = 0;
  // Called at the start of each stage (after θ is set), with a snapshot of that moment.
  virtual void stage_begin(const Snapshot& s) {}
  // Writes the observer's files and adds its results to summary.json.
  virtual void finish(const Snapshot& s, nlohmann::json& summary) {}
};

}  // namespace chute
