#pragma once
// Running sweep points: each point is a `chutelab run` child process (a crash or a bad input
// fails that point only), with its output in <point>/run.log. A ProcessPool keeps up to N
// children going; local sweeps and each MPI rank use one.
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <sys/types.h>

#include <nlohmann/json.hpp>

#include "studies/sweep/sweep_plan.hpp"
#include "studies/sweep/sweep_spec.hpp"

namespace chute {

// What became of one point.
struct PointResult {
  std::string status = "not_run";  // ok, failed, invalid, interrupted, not_run
  std::string error;               // for failed / invalid / interrupted points
  int exit_code = -1;              // of `chutelab run` (-1: never ran)
  bool reused = false;             // finished by an earlier invocation of the sweep
  nlohmann::json summary;          // the run's summary.json (null when none)
  std::string where;               // "rank 1 on host" under MPI (not in the table)

  nlohmann::json to_json() const;  // for the MPI messages
  static PointResult from_json(const nlohmann::json& j);
};

struct ExecOptions {
  std::string exe;            // the chutelab binary
  std::string out_dir;        // the sweep folder
  int threads_per_run = 1;
};

// The results known before anything runs: skipped (read back) and invalid points.
std::vector<PointResult> initial_results(const SweepSpec& s, const std::vector<PointPlan>& plans,
                                         const std::string& out_dir);

// The `chutelab run` command line of a point (resume: continue its last checkpoint).
std::vector<std::string> point_command(const SweepSpec& s, std::size_t point, bool resume, const ExecOptions& o);

class ProcessPool {
 public:
  ProcessPool(const SweepSpec& s, ExecOptions o, std::size_t capacity);
  ~ProcessPool();
  bool has_room() const { return kids_.size() < capacity_; }
  std::size_t running() const { return kids_.size(); }
  void start(std::size_t point, PointAction action);
  // Finished children since the last call (never blocks).
  std::vector<std::pair<std::size_t, PointResult>> reap();
  void terminate_all();  // one SIGTERM each: they checkpoint and exit (code 3)

 private:
  struct Kid {
    pid_t pid;
    std::size_t point;
    bool resume;
  };
  void spawn(std::size_t point, bool resume);
  const SweepSpec& s_;
  ExecOptions o_;
  std::size_t capacity_;
  std::vector<Kid> kids_;
};

// Runs the points whose plan is Run or Resume on this machine, up to `jobs` chains at once
// (sweep_chain.hpp; without a chain axis every point is a chain of its own), in order, until
// all have ended or a stop was requested (install_stop_handlers). results[i] is filled as point
// i ends; on_start / on_done report each (a point that could not start is "failed", one whose
// chain ended before it "not_run"). Defined in sweep_chain.cpp.
void run_points_locally(const SweepSpec& s, const std::vector<PointPlan>& plans, const ExecOptions& o,
                        std::size_t jobs, std::vector<PointResult>& results,
                        const std::function<void(std::size_t)>& on_start,
                        const std::function<void(std::size_t)>& on_done);

// SIGINT / SIGTERM to the sweep: stop handing out runs, forward one SIGTERM to the running ones.
void install_stop_handlers();
bool stop_requested();
void sleep_briefly();  // the polling interval of the schedulers

std::string self_executable();

}  // namespace chute
