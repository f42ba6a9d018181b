#include "run/run.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "io/run_folder.hpp"
#include "io/state_file.hpp"
#include "measure/health.hpp"
#include "run/configure.hpp"
#include "run/exit_codes.hpp"
#include "run/observers.hpp"
#include "run/preflight.hpp"
#include "run/progress.hpp"
#include "model/number_text.hpp"
#include "run/run_checkpoints.hpp"
#include "run_plots.hpp"

namespace chute {

namespace {
std::atomic<bool> g_stop{false};
// First SIGINT / SIGTERM: finish the step, checkpoint, exit. A second one: stop at once.
extern "C" void on_signal(int sig) {
  if (g_stop.exchange(true)) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

// The handlers for the span of the steps, the previous ones restored however the span ends.
struct SignalStop {
  explicit SignalStop(bool on) : on_(on) {
    if (!on_) return;
    g_stop = false;
    old_int_ = std::signal(SIGINT, on_signal);
    old_term_ = std::signal(SIGTERM, on_signal);
  }
  ~SignalStop() {
    if (!on_) return;
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }
  bool on_;
  void (*old_int_)(int) = SIG_DFL;
  void (*old_term_)(int) = SIG_DFL;
};

nlohmann::json stages_json(const std::vector<Stage>& st, const std::vector<std::string>& ended) {
  auto arr = nlohmann::json::array();
  for (std::size_t i = 0; i < st.size(); ++i)
    arr.push_back({{"name", st[i].name}, {"theta_deg", st[i].theta_deg}, {"duration", st[i].duration},
                   {"measure", st[i].measure}, {"until", to_string(st[i].until)},
                   {"ended_by", i < ended.size() ? ended[i] : "not reached"}});
  return arr;
}

}  // namespace

int resolve_threads(int requested) {
  return requested > 0 ? requested : std::max(1, omp_get_num_procs());
}

int report_result(const RunResult& r) {
  switch (r.status) {
    case RunStatus::Done:
      return 0;
    case RunStatus::Interrupted: {
      const double t = r.summary.value("time", 0.0);
      const long long step = r.summary.value("steps", 0LL);
      if (r.checkpoint.empty())
        std::fprintf(stderr, "interrupted at t = %.3f (step %lld)\n", t, step);
      else
        std::fprintf(stderr,
                     "interrupted at t = %.3f (step %lld); checkpoint written to %s\n"
                     "continue with: chutelab run --resume %s\n",
                     t, step, r.checkpoint.c_str(), r.dir.c_str());
      return 3;
    }
    case RunStatus::HealthStopped:
      std::fprintf(stderr, "error: run stopped by a health check: %s\n", r.error.c_str());
      if (!r.dir.empty()) std::fprintf(stderr, "state saved in %s/failed_state.h5\n", r.dir.c_str());
      return 4;
  }
  return 1;
}

Run::Run(const RunArgs& a, RunOptions o) : opt_(std::move(o)), quiet_(a.quiet) {
  if (a.resume) start_resumed(a);
  else start_fresh(a);
  record_.scene_toml = scene_.resolved_toml();
  record_.seed = cfg_.seed;
  record_.threads = threads_;
  record_.box = cfg_.box;
  if (checkpoint_) {
    const RunRecord& old = checkpoint_->run();
    record_.z_base = old.z_base;
    record_.theta_deg = old.theta_deg;
    record_.base_source = old.base_source;
    record_.base_build_s = old.base_build_s;
    record_.resumes = old.resumes + 1;
    record_.cpu_s = old.cpu_s;
    record_.wall_s = old.wall_s;
    continues_state_ = true;
    EngineOptions eo;
    eo.threads = threads_;
    eo.neighbor = cfg_.neighbor;
    engine_ = std::make_unique<Engine>(std::move(checkpoint_->state()), cfg_.box, cfg_.model, eo);
  } else {
    InitialState init = planned_init_ ? std::move(*planned_init_)
                                      : prepare_initial_state(scene_, cfg_, threads_, [this](const std::string& m) { log(m); });
    planned_init_.reset();
    record_.z_base = init.z_base;
    record_.theta_deg = init.theta_deg;
    record_.base_source = init.base_source;
    record_.base_build_s = init.base_build_s;
    continues_state_ = init.state != nullptr;
    engine_ = make_engine(init, cfg_, threads_);
    // The folder only now, with every check passed and the initial state in hand.
    if (opt_.folder) make_folder();
  }
  if (opt_.scene_observers) {
    try {
      observers_ = make_observers(scene_, cfg_, dir_);
    } catch (...) {
      remove_new_folder();
      throw;
    }
  }
  if (checkpoint_) {
    std::vector<Checkpointable*> obs;
    for (auto& ob : observers_) obs.push_back(ob.get());
    checkpoint_->load_all(obs);  // CheckpointError: bad input, nothing written yet
    log("resuming " + dir_ + " from " + checkpoint_->path() + " (t = " + std::to_string(engine_->time()) +
        ", step " + std::to_string(engine_->step()) + ")");
  }
}

Run::~Run() = default;

void Run::log(const std::string& m) const {
  if (!quiet_) std::printf("%s\n", m.c_str());
  std::fflush(stdout);
}

void Run::start_fresh(const RunArgs& a) {
  RunPlan plan = plan_run(a, opt_);  // every check, nothing made
  scene_ = std::move(plan.scene);
  cfg_ = std::move(plan.cfg);
  dir_ = std::move(plan.dir);
  threads_ = plan.threads;
  planned_init_ = std::move(plan.init);
  force_ = a.force;
}

void Run::make_folder() {
  std::error_code ec;
  made_folder_ = !std::filesystem::exists(dir_, ec);
  prepare_run_folder(dir_, force_, output_estimate(scene_, cfg_));  // refuses to overwrite
  // A forced new run must not leave an old run's checkpoints behind (a later --resume would
  // continue the old run).
  if (force_) prune_checkpoints(RunCheckpoints::folder(dir_), 0);
  write_text_atomic(dir_ + "/scene.toml", record_.scene_toml);
}

void Run::remove_new_folder() {
  std::error_code ec;
  if (made_folder_) std::filesystem::remove_all(dir_, ec);
  made_folder_ = false;
}

void Run::start_resumed(const RunArgs& a) {
  if (a.force) throw ResumeError("--resume continues a run folder; --force (start it anew) contradicts it");
  if (!a.sets.empty() && a.scene.empty())
    throw ResumeError("--set cannot change the scene of a run being resumed");
  std::string given;
  if (!a.scene.empty()) given = Scene::from_file(a.scene, a.sets).resolved_toml();
  dir_ = a.out;
  checkpoint_ = open_resume_checkpoint(dir_, given);
  const RunRecord& rec = checkpoint_->run();
  scene_ = Scene::from_resolved(rec.scene_toml);
  cfg_ = chute_config(scene_);
  apply_convergence_ends(scene_, cfg_.stages);  // the same stages as the run had
  if (static_cast<std::size_t>(rec.stage) >= cfg_.stages.size())
    throw ResumeError("checkpoint '" + checkpoint_->path() + "' refused: its stage " + std::to_string(rec.stage) +
                      " is past the scene's " + std::to_string(cfg_.stages.size()) + " stages");
  if (std::fabs(rec.box.lx - cfg_.box.lx) > 0 || std::fabs(rec.box.ly - cfg_.box.ly) > 0 || rec.seed != cfg_.seed)
    throw ResumeError("checkpoint '" + checkpoint_->path() + "' refused: its box or seed differs from its scene's");
  check_output_space(dir_, output_estimate(scene_, cfg_));
  threads_ = a.threads > 0 ? a.threads : static_cast<int>(rec.threads);
  if (threads_ != rec.threads)
    std::fprintf(stderr,
                 "warning: resuming with %d threads, the run used %lld: it continues correctly but not bit "
                 "for bit like the uninterrupted run\n",
                 threads_, static_cast<long long>(rec.threads));
}

nlohmann::json Run::summary(const RunOutcome& outcome) const {
  const Engine& e = *engine_;
  const std::size_t n_base = e.grains().count_fixed();
  nlohmann::json sum;
  sum["version"] = CHUTELAB_VERSION;
  sum["scene"] = scene_.name();
  sum["seed"] = cfg_.seed;
  sum["threads"] = threads_;
  sum["N_flowing"] = e.grains().size() - n_base;
  sum["N_base"] = n_base;
  sum["H_nominal"] = cfg_.h_nominal;
  sum["box"] = {{"lx", cfg_.box.lx}, {"ly", cfg_.box.ly}};
  sum["theta_deg"] = record_.theta_deg;
  sum["mu"] = cfg_.model.mu;
  sum["k_n"] = cfg_.model.k_n;
  sum["k_t"] = cfg_.model.k_t;
  sum["e_n"] = cfg_.model.e_n;
  sum["damping"] = to_string(cfg_.model.damping);
  sum["dt"] = cfg_.model.dt;
  sum["t_contact"] = cfg_.t_contact;
  sum["z_base"] = record_.z_base;
  sum["base_source"] = record_.base_source;
  sum["base_build_s"] = record_.base_build_s;
  sum["stages"] = stages_json(cfg_.stages, outcome.stage_end);
  sum["time"] = e.time();
  sum["steps"] = e.step();
  sum["neighbor_builds"] = e.neighbor_builds();
  sum["memory_bytes_per_grain"] = double(e.memory_bytes()) / double(e.grains().size());
  // The whole run's: a resumed run adds the processes before it (up to their last checkpoint).
  // cpu_s is the cost on a shared machine (wall_s x threads overstates it on a loaded one).
  sum["wall_s"] = record_.wall_s + outcome.wall_s;
  sum["cpu_s"] = record_.cpu_s + outcome.cpu_s;
  sum["wall_s_this_process"] = outcome.wall_s;
  sum["cpu_s_this_process"] = outcome.cpu_s;
  sum["particle_steps_per_s"] = outcome.particle_steps_per_s;
  sum["final_kinetic_energy"] = kinetic_energy(e.grains());
  sum["final_rotational_energy"] = rotational_energy(e.grains());
  sum["interrupted"] = outcome.interrupted;
  sum["resumes"] = record_.resumes;
  return sum;
}

RunResult Run::stopped_by_health(const std::string& why) {
  RunResult r;
  r.status = RunStatus::HealthStopped;
  r.error = why;
  r.summary = {{"version", CHUTELAB_VERSION}, {"scene", scene_.name()}, {"error", why},
               {"time", engine_->time()}, {"steps", engine_->step()}};
  if (opt_.folder) {
    r.dir = dir_;
    // Keep the evidence: the state at the moment of failure, and a summary saying why.
    write_state_atomic(dir_ + "/failed_state.h5", engine_->state(),
                       StateMeta{cfg_.box, record_.theta_deg, record_.z_base, scene_.resolved_toml()});
    write_text_atomic(dir_ + "/summary.json", r.summary.dump(2) + "\n");
  }
  return r;
}

RunResult Run::execute(const std::atomic<bool>* stop) {
  Engine& e = *engine_;
  std::unique_ptr<Progress> progress;
  if (opt_.progress) progress = std::make_unique<Progress>(scene_.num("output.progress_interval"), quiet_);
  Runner runner(e, cfg_.stages, progress.get());
  runner.set_chute(record_.theta_deg, record_.z_base);
  std::vector<const Checkpointable*> all;
  for (auto& o : observers_) {
    runner.add(o.get());
    all.push_back(o.get());
  }
  for (auto* o : extra_) {
    runner.add(o);
    all.push_back(o);
  }
  if (checkpoint_) {
    const RunRecord& old = checkpoint_->run();
    runner.set_position({static_cast<std::size_t>(old.stage), old.stage_start_step, old.stage_end, old.theta_deg});
    checkpoint_.reset();  // closes the file: pruning may delete it
  }
  const std::size_t n_base = e.grains().count_fixed();
  log("run " + scene_.name() + ": " + std::to_string(e.grains().size() - n_base) + " flowing + " +
      std::to_string(n_base) + " base grains, dt = " + std::to_string(cfg_.model.dt) + ", " +
      std::to_string(threads_) + " thread(s) -> " + dir_);
  if (opt_.stage_judge) {
    // The judge reads the observers' state only, which a checkpoint restores.
    const JudgeSpec judge = make_stage_judge(observers_, scene_);
    runner.set_judge(judge.judge, judge.check_interval);
  }
  std::unique_ptr<RunCheckpoints> checkpoints;
  if (opt_.checkpoints && opt_.folder) {
    checkpoints = std::make_unique<RunCheckpoints>(dir_, static_cast<std::size_t>(scene_.integer("checkpoint.keep")),
                                                   record_, e, all);
    const double ck_dt = scene_.num("checkpoint.interval");
    runner.set_checkpoint([&](const RunnerPosition& p) { checkpoints->write(p); },
                          ck_dt > 0 ? std::max<std::int64_t>(1, std::llround(ck_dt / cfg_.model.dt)) : 0);
  }

  RunOutcome outcome;
  try {
    const SignalStop signals(opt_.stop_on_signal && !stop);
    outcome = runner.run(stop ? stop : opt_.stop_on_signal ? &g_stop : nullptr);
    record_.theta_deg = runner.position().theta_deg;
  } catch (const HealthError& x) {
    record_.theta_deg = runner.position().theta_deg;
    return stopped_by_health(x.what());
  } catch (const DiskFullError& x) {
    stopped_by_full_disk(x, checkpoints.get());
  }
  try {
    return finish(outcome, runner, checkpoints.get());
  } catch (const DiskFullError& x) {
    stopped_by_full_disk(x, checkpoints.get());
  }
}

void Run::stopped_by_full_disk(const DiskFullError& x, const RunCheckpoints* checkpoints) const {
  // The step loop stops at the first write that does not fit; what was complete before it is
  // on the disk (atomic writes), the newest checkpoint among it.
  std::string how = "no checkpoint was written";
  if (checkpoints && !checkpoints->last_file().empty())
    how = "the newest complete checkpoint is " + checkpoints->last_file() +
          "; free some space and continue with: chutelab run --resume " + dir_;
  else if (opt_.folder)
    how = "no checkpoint was written yet (checkpoint.interval); free some space and run again with --force";
  throw DiskFullError(std::string(x.what()) + "; the run stopped at t = " + number_text(engine_->time()) + " (step " +
                      std::to_string(engine_->step()) + "): " + how);
}

RunResult Run::finish(const RunOutcome& outcome, Runner& runner, RunCheckpoints* checkpoints) {
  Engine& e = *engine_;
  if (steps_done_) steps_done_(outcome);

  RunResult r;
  r.dir = dir_;
  r.outcome = outcome;
  r.summary = summary(outcome);
  if (outcome.interrupted) {
    // No final outputs: the checkpoint holds the run, `--resume` finishes it.
    r.status = RunStatus::Interrupted;
    if (opt_.folder) write_text_atomic(dir_ + "/summary.json", r.summary.dump(2) + "\n");
    if (checkpoints) {
      if (checkpoints->last_step() != e.step()) {
        char b[128];
        std::snprintf(b, sizeof b, "interrupted at t = %.3f, but the checkpoint could not be written", e.time());
        throw std::runtime_error(b);
      }
      r.checkpoint = checkpoints->last_file();
    }
    return r;
  }
  {
    const Snapshot s = runner.snapshot();
    for (auto& o : observers_) o->finish(s, r.summary);
    for (auto* o : extra_) o->finish(s, r.summary);
  }
  if (summary_hook_) summary_hook_(r.summary);
  if (opt_.folder) {
    if (opt_.final_state && scene_.boolean("output.final_state"))
      write_state_atomic(dir_ + "/final_state.h5", e.state(), StateMeta{cfg_.box, record_.theta_deg, record_.z_base, scene_.resolved_toml()});
    write_text_atomic(dir_ + "/summary.json", r.summary.dump(2) + "\n");
    if (opt_.plots && scene_.boolean("output.plots")) draw_plots();
  }
  if (r.summary.contains("health")) {
    const auto& h = r.summary["health"];
    char line[256];
    std::snprintf(line, sizeof line,
                  "health: energy balance residual %.2e (relative); overlaps mean %.2e d, max %.2e d "
                  "(rule of thumb: mean below %.3g d %s)",
                  h.value("energy_residual", 0.0), h.value("overlap_mean", 0.0), h.value("overlap_max", 0.0),
                  h.value("overlap_rule", 0.0), h.value("overlap_rule_ok", true) ? "holds" : "NOT met");
    log(line);
  }
  log("done in " + std::to_string(outcome.wall_s) + " s (" + std::to_string(outcome.particle_steps_per_s / 1e6) +
      " M particle-steps/s); results in " + dir_);
  return r;
}

void Run::draw_plots() const {
  // The run's own figures; one that cannot be drawn is a note, the run's results stand.
  std::vector<std::string> notes;
  try {
    for (const auto& f : plot_run(dir_, dir_ + "/plots", &notes)) log("plot: " + f);
  } catch (const DiskFullError&) {
    throw;
  } catch (const std::exception& e) {
    notes.push_back(e.what());
  }
  for (const auto& n : notes) log("plots: " + n);
}

int run_scene(const RunArgs& a, nlohmann::json* summary_out) {
  try {
    RunOptions o;
    o.stop_on_signal = true;
    Run run(a, o);
    const RunResult r = run.execute();
    if (summary_out && r.status == RunStatus::Done) *summary_out = r.summary;
    return report_result(r);
  } catch (...) {
    return report_failure(std::current_exception());
  }
}

}  // namespace chute
