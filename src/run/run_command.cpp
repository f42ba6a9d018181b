#include "run/run_command.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "run/configure.hpp"
#include "run/exit_codes.hpp"
#include "run/observers.hpp"
#include "run/run_checkpoints.hpp"
#include "run/runner.hpp"
#include "io/run_folder.hpp"
#include "io/scene.hpp"
#include "io/state_file.hpp"
#include "measure/health.hpp"

namespace chute {

namespace fs = std::filesystem;

namespace {
std::atomic<bool> g_stop{false};
// First SIGINT / SIGTERM: finish the step, checkpoint, exit. A second one: stop at once.
extern "C" void on_signal(int sig) {
  if (g_stop.exchange(true)) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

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

int check_scene(const std::string& path, const std::vector<std::string>& sets) {
  try {
    Scene s = Scene::from_file(path, sets);
    ChuteConfig c = chute_config(s);
    apply_convergence_ends(s, c.stages);
    check_input_files(s);
    std::printf("%s: valid\n", path.c_str());
    std::printf("  box %.4g x %.4g d, H = %.4g d -> %zu flowing grains on a %.4g d bumpy base\n",
                c.box.lx, c.box.ly, c.h_nominal, c.flowing_count(), c.base.depth);
    std::printf("  k_n = %.4g, k_t = %.4g, e_n = %.3g (%s damping), mu = %.3g\n", c.model.k_n,
                c.model.k_t, c.model.e_n, to_string(c.model.damping), c.model.mu);
    std::printf("  t_c = %.4g, dt = %.4g (t_c / %.1f)\n", c.t_contact, c.model.dt, c.t_contact / c.model.dt);
    for (auto& st : c.stages)
      std::printf("  stage %-10s theta = %5.2f deg  %8.2f time units%s%s\n", st.name.c_str(),
                  st.theta_deg, st.duration, st.measure ? "  (measured)" : "",
                  st.until != StageEnd::Duration ? (std::string("  until ") + to_string(st.until)).c_str() : "");
    return 0;
  } catch (const SceneError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}

namespace {
// What a run starts from: a fresh scene, or the checkpoint of an interrupted run.
struct RunStart {
  Scene scene;
  ChuteConfig cfg;
  std::string dir;
  int threads = 1;
  std::unique_ptr<CheckpointReader> checkpoint;  // set when resuming
};

// Output a run writes at most: final state, keep + 1 checkpoints (one being written).
std::uint64_t output_estimate(const Scene& s, const ChuteConfig& c) {
  const double grains = (c.h_nominal + 0.6 * (c.base.depth + c.d_max) * c.density()) * c.box.lx * c.box.ly;
  const double per_state = 350.0 * grains + 65536.0;  // ~ bytes per grain in a state file
  return static_cast<std::uint64_t>(per_state * double(s.integer("checkpoint.keep") + 2));
}

RunStart start_fresh(const RunArgs& a) {
  RunStart r;
  if (a.scene.empty()) throw SceneError("", "a scene file is required (or --resume RUN_DIR)");
  r.scene = Scene::from_file(a.scene, a.sets);
  r.cfg = chute_config(r.scene);
  apply_convergence_ends(r.scene, r.cfg.stages);
  check_input_files(r.scene);
  r.dir = a.out.empty() ? "runs/" + r.scene.name() : a.out;
  prepare_run_folder(r.dir, a.force, output_estimate(r.scene, r.cfg));  // refuses to overwrite
  // A forced new run must not leave an old run's checkpoints behind (a later --resume would
  // continue the old run).
  if (a.force) prune_checkpoints(RunCheckpoints::folder(r.dir), 0);
  r.threads = resolve_threads(a.threads);
  return r;
}

RunStart start_resumed(const RunArgs& a) {
  RunStart r;
  if (a.force) throw ResumeError("--resume continues a run folder; --force (start it anew) contradicts it");
  if (!a.sets.empty() && a.scene.empty())
    throw ResumeError("--set cannot change the scene of a run being resumed");
  std::string given;
  if (!a.scene.empty()) given = Scene::from_file(a.scene, a.sets).resolved_toml();
  r.dir = a.out;
  r.checkpoint = open_resume_checkpoint(r.dir, given);
  const RunRecord& rec = r.checkpoint->run();
  r.scene = Scene::from_resolved(rec.scene_toml);
  r.cfg = chute_config(r.scene);
  apply_convergence_ends(r.scene, r.cfg.stages);  // the same stages as the run had
  if (static_cast<std::size_t>(rec.stage) >= r.cfg.stages.size())
    throw ResumeError("checkpoint '" + r.checkpoint->path() + "' refused: its stage " + std::to_string(rec.stage) +
                      " is past the scene's " + std::to_string(r.cfg.stages.size()) + " stages");
  if (std::fabs(rec.box.lx - r.cfg.box.lx) > 0 || std::fabs(rec.box.ly - r.cfg.box.ly) > 0 ||
      rec.seed != r.cfg.seed)
    throw ResumeError("checkpoint '" + r.checkpoint->path() + "' refused: its box or seed differs from its scene's");
  check_output_space(r.dir, output_estimate(r.scene, r.cfg));
  r.threads = a.threads > 0 ? a.threads : static_cast<int>(rec.threads);
  if (r.threads != rec.threads)
    std::fprintf(stderr,
                 "warning: resuming with %d threads, the run used %lld: it continues correctly but not bit "
                 "for bit like the uninterrupted run\n",
                 r.threads, static_cast<long long>(rec.threads));
  return r;
}
}  // namespace

int run_scene(const RunArgs& a, nlohmann::json* summary_out) {
  RunStart rs;
  try {
    rs = a.resume ? start_resumed(a) : start_fresh(a);
  } catch (...) {
    return report_failure(std::current_exception());
  }
  const Scene& scene = rs.scene;
  const ChuteConfig& cfg = rs.cfg;
  const std::string& dir = rs.dir;
  const int threads = rs.threads;
  auto log = [&](const std::string& m) {
    if (!a.quiet) std::printf("%s\n", m.c_str());
    std::fflush(stdout);
  };
  try {
    EngineOptions eo;
    eo.threads = threads;
    eo.neighbor = cfg.neighbor;
    std::unique_ptr<Engine> engine;
    RunRecord record;  // the run's facts for checkpoints and summary.json
    record.scene_toml = scene.resolved_toml();
    record.seed = cfg.seed;
    record.threads = threads;
    record.box = cfg.box;
    if (rs.checkpoint) {
      const RunRecord& old = rs.checkpoint->run();
      record.z_base = old.z_base;
      record.base_source = old.base_source;
      record.base_build_s = old.base_build_s;
      record.resumes = old.resumes + 1;
      engine = std::make_unique<Engine>(std::move(rs.checkpoint->state()), cfg.box, cfg.model, eo);
    } else {
      write_text_atomic(dir + "/scene.toml", record.scene_toml);
      InitialState init = prepare_initial_state(scene, cfg, threads, log);
      record.z_base = init.z_base;
      record.base_source = init.base_source;
      record.base_build_s = init.base_build_s;
      engine = make_engine(init, cfg, threads);
    }
    engine->set_z_base(record.z_base);
    const std::size_t n_base = engine->grains().count_fixed();
    const std::size_t n_flowing = engine->grains().size() - n_base;

    Progress progress(scene.num("output.progress_interval"), a.quiet);
    Runner runner(*engine, cfg.stages, &progress);
    auto observers = make_observers(scene, cfg, dir);
    std::vector<Observer*> obs;
    std::vector<const Observer*> cobs;
    for (auto& o : observers) {
      runner.add(o.get());
      obs.push_back(o.get());
      cobs.push_back(o.get());
    }
    if (rs.checkpoint) {
      rs.checkpoint->load_all(obs);  // CheckpointError: bad input, nothing written yet
      const RunRecord& old = rs.checkpoint->run();
      runner.set_position({static_cast<std::size_t>(old.stage), old.stage_start_step, old.stage_end});
      log("resuming " + dir + " from " + rs.checkpoint->path() + " (t = " + std::to_string(engine->time()) +
          ", step " + std::to_string(engine->step()) + ")");
      rs.checkpoint.reset();  // closes the file: pruning may delete it
    }
    log("run " + scene.name() + ": " + std::to_string(n_flowing) + " flowing + " + std::to_string(n_base) +
        " base grains, dt = " + std::to_string(cfg.model.dt) + ", " + std::to_string(threads) +
        " thread(s) -> " + dir);
    // The judge reads the observers' state only, which a checkpoint restores (load_all above).
    const JudgeSpec judge = make_stage_judge(observers, scene);
    runner.set_judge(judge.judge, judge.check_interval);
    RunCheckpoints checkpoints(dir, static_cast<std::size_t>(scene.integer("checkpoint.keep")), record, *engine, cobs);
    const double ck_dt = scene.num("checkpoint.interval");
    runner.set_checkpoint([&](const RunnerPosition& p) { checkpoints.write(p); },
                          ck_dt > 0 ? std::max<std::int64_t>(1, std::llround(ck_dt / cfg.model.dt)) : 0);

    g_stop = false;
    auto old_int = std::signal(SIGINT, on_signal);
    auto old_term = std::signal(SIGTERM, on_signal);
    RunOutcome outcome;
    try {
      outcome = runner.run(&g_stop);
    } catch (const HealthError& e) {
      std::signal(SIGINT, old_int);
      std::signal(SIGTERM, old_term);
      // Keep the evidence: the state at the moment of failure, and a summary saying why.
      write_state_atomic(dir + "/failed_state.h5", engine->state(),
                         StateMeta{cfg.box, record.z_base, scene.resolved_toml()});
      nlohmann::json sum{{"version", CHUTELAB_VERSION}, {"scene", scene.name()}, {"error", e.what()},
                         {"time", engine->time()}, {"steps", engine->step()}};
      write_text_atomic(dir + "/summary.json", sum.dump(2) + "\n");
      std::fprintf(stderr, "error: run stopped by a health check: %s\nstate saved in %s/failed_state.h5\n",
                   e.what(), dir.c_str());
      return 4;
    }
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);

    nlohmann::json sum;
    sum["version"] = CHUTELAB_VERSION;
    sum["scene"] = scene.name();
    sum["seed"] = cfg.seed;
    sum["threads"] = threads;
    sum["N_flowing"] = n_flowing;
    sum["N_base"] = n_base;
    sum["H_nominal"] = cfg.h_nominal;
    sum["box"] = {{"lx", cfg.box.lx}, {"ly", cfg.box.ly}};
    sum["theta_deg"] = engine->theta_deg();
    sum["mu"] = cfg.model.mu;
    sum["k_n"] = cfg.model.k_n;
    sum["k_t"] = cfg.model.k_t;
    sum["e_n"] = cfg.model.e_n;
    sum["damping"] = to_string(cfg.model.damping);
    sum["dt"] = cfg.model.dt;
    sum["t_contact"] = cfg.t_contact;
    sum["z_base"] = record.z_base;
    sum["base_source"] = record.base_source;
    sum["base_build_s"] = record.base_build_s;
    sum["stages"] = stages_json(cfg.stages, outcome.stage_end);
    sum["time"] = engine->time();
    sum["steps"] = engine->step();
    sum["neighbor_builds"] = engine->neighbor_builds();
    sum["memory_bytes_per_grain"] = double(engine->memory_bytes()) / double(engine->grains().size());
    sum["wall_s"] = outcome.wall_s;  // of this process (since the resume, when resumed)
    sum["cpu_s"] = outcome.cpu_s;    // likewise; wall_s x threads overstates it on a loaded machine
    sum["particle_steps_per_s"] = outcome.particle_steps_per_s;
    sum["final_kinetic_energy"] = kinetic_energy(engine->grains());
    sum["final_rotational_energy"] = rotational_energy(engine->grains());
    sum["interrupted"] = outcome.interrupted;
    sum["resumes"] = record.resumes;
    if (outcome.interrupted) {
      // No final outputs: the checkpoint holds the run, `--resume` finishes it.
      write_text_atomic(dir + "/summary.json", sum.dump(2) + "\n");
      if (checkpoints.last_step() != engine->step()) {
        std::fprintf(stderr, "error: interrupted at t = %.3f, but the checkpoint could not be written\n",
                     engine->time());
        return 1;
      }
      std::fprintf(stderr,
                   "interrupted at t = %.3f (step %lld); checkpoint written to %s\n"
                   "continue with: chutelab run --resume %s\n",
                   engine->time(), static_cast<long long>(engine->step()), checkpoints.last_file().c_str(),
                   dir.c_str());
      return 3;
    }
    {
      const Snapshot s = runner.snapshot();
      for (auto& o : observers) o->finish(s, sum);
    }
    if (scene.boolean("output.final_state"))
      write_state_atomic(dir + "/final_state.h5", engine->state(),
                         StateMeta{cfg.box, record.z_base, scene.resolved_toml()});
    write_text_atomic(dir + "/summary.json", sum.dump(2) + "\n");
    if (summary_out) *summary_out = sum;
    if (sum.contains("health")) {
      const auto& h = sum["health"];
      char line[256];
      std::snprintf(line, sizeof line,
                    "health: energy balance residual %.2e (relative); overlaps mean %.2e d, max %.2e d "
                    "(rule of thumb: mean below %.3g d %s)",
                    h.value("energy_residual", 0.0), h.value("overlap_mean", 0.0), h.value("overlap_max", 0.0),
                    h.value("overlap_rule", 0.0), h.value("overlap_rule_ok", true) ? "holds" : "NOT met");
      log(line);
    }
    log("done in " + std::to_string(outcome.wall_s) + " s (" +
        std::to_string(outcome.particle_steps_per_s / 1e6) + " M particle-steps/s); results in " + dir);
    return 0;
  } catch (...) {
    return report_failure(std::current_exception());
  }
}

}  // namespace chute
