#pragma once
// The one run: scene → configuration → initial state → engine → observers → summary.json.
// Every entry point that runs a flow builds a Run and only adds observers or hooks: `run` (and
// through it every sweep and trade-off point, which are `chutelab run` children), the demo's
// panels and its probe, `live` (which steers the engine itself) and the bench worker.
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "chute/chute_config.hpp"
#include "engine/engine.hpp"
#include "io/checkpoint.hpp"
#include "io/output_file.hpp"
#include "io/scene.hpp"
#include "run/configure.hpp"
#include "measure/observer.hpp"
#include "run/runner.hpp"

namespace chute {

class RunCheckpoints;

struct RunArgs {
  std::string scene;                 // path to the scene file
  std::vector<std::string> sets;     // --set key=value
  std::string out;                   // run folder ("" = runs/<scene name>); with resume: the one to continue
  int threads = 0;                   // 0 = all cores
  bool force = false;                // overwrite an existing run folder
  bool quiet = false;                // no progress output
  bool resume = false;               // continue the run folder `out` from its newest checkpoint
};

// What an entry point takes of the run; the defaults are `chutelab run`'s.
struct RunOptions {
  std::string default_prefix = "runs/";  // the folder is prefix + scene name when RunArgs::out is empty
  bool folder = true;           // a run folder: scene.toml, summary.json, final/failed_state.h5
  bool scene_observers = true;  // the observers the scene's keys ask for (health, profiles, ...)
  bool stage_judge = true;      // stages end early by their `until` conditions
  bool checkpoints = true;      // checkpoint.interval, and one when a stop is requested
  bool final_state = true;      // final_state.h5 when output.final_state says so
  bool plots = true;            // plots/profiles.png, plots/timeseries.png when output.plots says so
  bool progress = true;         // the progress bar or lines (never with RunArgs::quiet)
  bool stop_on_signal = false;  // SIGINT / SIGTERM: finish the step, checkpoint, stop
};

enum class RunStatus { Done, Interrupted, HealthStopped };

struct RunResult {
  RunStatus status = RunStatus::Done;
  std::string dir;
  nlohmann::json summary;   // what summary.json holds (also when there is no run folder)
  RunOutcome outcome;
  std::string error;        // the health check's message (HealthStopped)
  std::string checkpoint;   // the checkpoint an interrupted run continues from
};

// The exit code of a finished run (0 done, 3 interrupted, 4 stopped by a health check), after
// printing what the user needs to know about an interruption or a health stop.
int report_result(const RunResult& r);

class Run {
 public:
  // Resolves the scene (or, with a.resume, the run folder's checkpoint), makes the run folder,
  // builds or loads the initial state, the engine and the scene's observers. Throws
  // SceneError, RunFolderError, ResumeError or CheckpointError on bad input.
  explicit Run(const RunArgs& a, RunOptions o = {});
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  const Scene& scene() const { return scene_; }
  const ChuteConfig& config() const { return cfg_; }
  const std::string& dir() const { return dir_; }
  int threads() const { return threads_; }
  const RunRecord& record() const { return record_; }
  Engine& engine() { return *engine_; }
  // The engine continues a saved state (a ChuteLab state file or a checkpoint), forces and
  // contact history included, rather than starting from placed grains.
  bool continues_state() const { return continues_state_; }
  const std::vector<std::unique_ptr<Observer>>& scene_observers() const { return observers_; }

  // Extra observers, after the scene's, in the order added (they are called in that order).
  void add(Observer* o) { extra_.push_back(o); }
  // Replaces the scene's protocol (before execute()).
  void set_stages(std::vector<Stage> stages) { cfg_.stages = std::move(stages); }
  // Hooks: right after the last step (before any observer finishes), and on the summary just
  // before summary.json is written.
  void on_steps_done(std::function<void(const RunOutcome&)> f) { steps_done_ = std::move(f); }
  void on_summary(std::function<void(nlohmann::json&)> f) { summary_hook_ = std::move(f); }
  void log(const std::string& m) const;

  // Runs the protocol to its end (or until *stop), lets the observers finish, writes the run
  // folder's summary.json and final state. A health check's stop is a result (the state at
  // the failure and a summary saying why are kept); other failures are thrown.
  RunResult execute(const std::atomic<bool>* stop = nullptr);

 private:
  void start_fresh(const RunArgs& a);
  void start_resumed(const RunArgs& a);
  void make_folder();        // the run folder and its scene.toml, after every check passed
  void remove_new_folder();  // a setup that failed after make_folder leaves nothing behind
  nlohmann::json summary(const RunOutcome& outcome) const;  // the one summary.json writer
  RunResult stopped_by_health(const std::string& why);
  void draw_plots() const;
  RunResult finish(const RunOutcome& outcome, Runner& runner, RunCheckpoints* checkpoints);
  [[noreturn]] void stopped_by_full_disk(const struct DiskFullError& x, const RunCheckpoints* checkpoints) const;

  RunOptions opt_;
  bool quiet_ = false;
  Scene scene_;
  ChuteConfig cfg_;
  std::string dir_;
  int threads_ = 1;
  bool continues_state_ = false;
  RunRecord record_;  // the run's facts for checkpoints and summary.json
  std::unique_ptr<CheckpointReader> checkpoint_;  // while resuming, until execute()
  std::unique_ptr<InitialState> planned_init_;    // read by the plan (initial_state), until the engine
  bool force_ = false, made_folder_ = false;
  std::unique_ptr<Engine> engine_;
  std::vector<std::unique_ptr<Observer>> observers_;  // the scene's
  std::vector<Observer*> extra_;
  std::function<void(const RunOutcome&)> steps_done_;
  std::function<void(nlohmann::json&)> summary_hook_;
};

// `chutelab run` and the demo's panels: a Run with its failures and result mapped to the exit
// code (report_failure, report_result); the summary is returned through summary_out.
int run_scene(const RunArgs& a, nlohmann::json* summary_out = nullptr);

int resolve_threads(int requested);

}  // namespace chute
