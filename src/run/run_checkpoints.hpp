#pragma once
// A run's checkpoints: the writer the Runner calls (periodically and when interrupted), and
// the choice and checks of the checkpoint `chutelab run --resume RUN_DIR` continues from.
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "run/runner.hpp"
#include "engine/engine.hpp"
#include "io/checkpoint.hpp"

namespace chute {

// Bad input for --resume (no run folder, no checkpoint, a refused checkpoint): exit code 2.
struct ResumeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class RunCheckpoints {
 public:
  // record: everything but the protocol position, which each write takes from the runner.
  RunCheckpoints(const std::string& run_dir, std::size_t keep, RunRecord record, const Engine& e,
                 std::vector<const Checkpointable*> observers);
  // The Runner's hook: writes <run>/checkpoints/ckpt-<step>.h5, then keeps the newest `keep`.
  // A failed write is reported on stderr and the run goes on (older checkpoints stay).
  void write(const RunnerPosition& p);
  const std::string& last_file() const { return last_; }     // "" if none written
  std::int64_t last_step() const { return last_step_; }      // -1 if none written
  static std::string folder(const std::string& run_dir) { return run_dir + "/checkpoints"; }

 private:
  std::string dir_;
  std::size_t keep_;
  RunRecord record_;
  const Engine& e_;
  std::vector<const Checkpointable*> observers_;
  std::string last_;
  std::int64_t last_step_ = -1;
  // This process's clocks when it began: each checkpoint adds what it spent since to the
  // record's cpu_s / wall_s (those of the processes before it).
  double cpu0_;
  std::chrono::steady_clock::time_point wall0_;
};

// The newest checkpoint of run_dir, verified, written for the scene in run_dir/scene.toml (and
// for scene_toml too when that is not empty: the resolved scene given on the command line).
// Throws ResumeError naming the file and the reason; reads only, writes nothing.
std::unique_ptr<CheckpointReader> open_resume_checkpoint(const std::string& run_dir,
                                                         const std::string& scene_toml);

}  // namespace chute
