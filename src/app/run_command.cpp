#include "app/run_command.hpp"

#include <omp.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/configure.hpp"
#include "app/observers.hpp"
#include "app/runner.hpp"
#include "io/run_folder.hpp"
#include "io/scene.hpp"
#include "io/state_file.hpp"
#include "measure/health.hpp"

namespace chute {

namespace fs = std::filesystem;

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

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

int run_scene(const RunArgs& a, nlohmann::json* summary_out) {
  Scene scene;
  ChuteConfig cfg;
  std::string dir;
  try {
    scene = Scene::from_file(a.scene, a.sets);
    cfg = chute_config(scene);
    apply_convergence_ends(scene, cfg.stages);
    dir = a.out.empty() ? "runs/" + scene.name() : a.out;
    prepare_run_folder(dir, a.force);  // refuses to overwrite; checks it is writable
  } catch (const SceneError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const RunFolderError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  const int threads = resolve_threads(a.threads);
  auto log = [&](const std::string& m) {
    if (!a.quiet) std::printf("%s\n", m.c_str());
    std::fflush(stdout);
  };
  try {
    write_text_atomic(dir + "/scene.toml", scene.resolved_toml());
    InitialState init = prepare_initial_state(scene, cfg, threads, log);
    EngineOptions eo;
    eo.threads = threads;
    eo.neighbor = cfg.neighbor;
    std::unique_ptr<Engine> engine;
    if (init.state) engine = std::make_unique<Engine>(std::move(*init.state), cfg.box, cfg.model, eo);
    else engine = std::make_unique<Engine>(std::move(init.grains), cfg.box, cfg.model, eo);
    engine->set_z_base(init.z_base);
    log("run " + scene.name() + ": " + std::to_string(init.n_flowing) + " flowing + " +
        std::to_string(init.n_base) + " base grains, dt = " + std::to_string(cfg.model.dt) + ", " +
        std::to_string(threads) + " thread(s) -> " + dir);

    Progress progress(scene.num("output.progress_interval"), a.quiet);
    Runner runner(*engine, cfg.stages, &progress);
    auto observers = make_observers(scene, cfg, dir);
    for (auto& o : observers) runner.add(o.get());
    const JudgeSpec judge = make_stage_judge(observers, scene);
    runner.set_judge(judge.judge, judge.check_interval);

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
                         StateMeta{cfg.box, init.z_base, scene.resolved_toml()});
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
    sum["N_flowing"] = init.n_flowing;
    sum["N_base"] = init.n_base;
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
    sum["z_base"] = init.z_base;
    sum["base_source"] = init.base_source;
    sum["base_build_s"] = init.base_build_s;
    sum["stages"] = stages_json(cfg.stages, outcome.stage_end);
    sum["time"] = engine->time();
    sum["steps"] = engine->step();
    sum["neighbor_builds"] = engine->neighbor_builds();
    sum["memory_bytes_per_grain"] = double(engine->memory_bytes()) / double(engine->grains().size());
    sum["wall_s"] = outcome.wall_s;
    sum["particle_steps_per_s"] = outcome.particle_steps_per_s;
    sum["final_kinetic_energy"] = kinetic_energy(engine->grains());
    sum["final_rotational_energy"] = rotational_energy(engine->grains());
    sum["interrupted"] = outcome.interrupted;
    {
      const Snapshot s = runner.snapshot();
      for (auto& o : observers) o->finish(s, sum);
    }
    if (scene.boolean("output.final_state"))
      write_state_atomic(dir + "/final_state.h5", engine->state(),
                         StateMeta{cfg.box, init.z_base, scene.resolved_toml()});
    write_text_atomic(dir + "/summary.json", sum.dump(2) + "\n");
    if (summary_out) *summary_out = sum;
    if (outcome.interrupted) {
      std::fprintf(stderr, "interrupted at t = %.3f; state saved in %s\n", engine->time(), dir.c_str());
      return 3;
    }
    log("done in " + std::to_string(outcome.wall_s) + " s (" +
        std::to_string(outcome.particle_steps_per_s / 1e6) + " M particle-steps/s); results in " + dir);
    return 0;
  } catch (const SceneError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

}  // namespace chute
