#pragma once
// Drives an engine through the protocol's stages, calling observers at their intervals and
// reporting progress. Knows nothing of files: observers and the command write those.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "run/progress.hpp"
#include "chute/protocol.hpp"
#include "engine/engine.hpp"
#include "measure/observer.hpp"

namespace chute {

// Decides, from a snapshot taken every check interval, whether a stage ends early: what ended
// it ("arrested", "relaxed", ...), or "" to go on.
using StageJudge = std::function<std::string(const Stage&, const Snapshot&)>;

struct RunnerPosition {  // where in the protocol the run is (saved in checkpoints)
  std::size_t stage = 0;
  std::int64_t stage_start_step = 0;
  std::vector<std::string> stage_end;  // how each finished stage ended
  double theta_deg = 0.0;  // the chute's inclination now: the current stage's, once it has begun
};

// Called at a step boundary inside a stage (after its stage_begin, before the next step), so
// a run continued from what it saves repeats exactly what the uninterrupted run does next.
using CheckpointHook = std::function<void(const RunnerPosition&)>;

// CPU seconds of the whole process so far (every thread).
double process_cpu_seconds();

struct RunOutcome {
  double wall_s = 0;
  double cpu_s = 0;  // CPU time of the process (all threads) over the same span: the cost on a shared machine
  double particle_steps_per_s = 0;
  bool interrupted = false;  // a stop was requested (signal) before the end
  std::vector<std::string> stage_end;  // per stage: "duration", "arrested", "steady", ...
};

class Runner {
 public:
  Runner(Engine& e, std::vector<Stage> stages, Progress* progress);
  void add(Observer* o) { observers_.push_back(o); }
  void set_judge(StageJudge j, double check_interval) { judge_ = std::move(j); check_dt_ = check_interval; }
  // Continue from a checkpoint: the stage at p.stage has begun already (no stage_begin again).
  void set_position(RunnerPosition p) { pos_ = std::move(p); resumed_ = true; }
  // The chute before the first stage begins: its inclination (that of the state the engine
  // starts from) and its base height (z = 0 of profiles), both passed on in snapshots.
  void set_chute(double theta_deg, double z_base) {
    pos_.theta_deg = theta_deg;
    z_base_ = z_base;
  }
  // hook runs every interval_steps (global step multiples; 0 = never) and once when a stop
  // is requested.
  void set_checkpoint(CheckpointHook hook, std::int64_t interval_steps) {
    checkpoint_ = std::move(hook);
    checkpoint_steps_ = interval_steps;
  }
  const RunnerPosition& position() const { return pos_; }
  const std::vector<Stage>& stages() const { return stages_; }
  const Stage* current_stage() const { return pos_.stage < stages_.size() ? &stages_[pos_.stage] : nullptr; }
  double total_time() const;  // simulated time of the whole protocol (at full durations)

  // Runs to the end (or until *stop becomes true, checked between steps).
  RunOutcome run(const std::atomic<bool>* stop = nullptr);
  // Snapshot for observers: the engine's view with the chute's inclination and base height and
  // the current stage's name and measuring flag.
  Snapshot snapshot() const;

 private:
  Engine& e_;
  std::vector<Stage> stages_;
  std::vector<Observer*> observers_;
  Progress* progress_;
  StageJudge judge_;
  double check_dt_ = 1.0;
  RunnerPosition pos_;
  double z_base_ = 0.0;
  bool resumed_ = false;
  CheckpointHook checkpoint_;
  std::int64_t checkpoint_steps_ = 0;
  std::int64_t last_checkpoint_step_ = -1;
};

}  // namespace chute
