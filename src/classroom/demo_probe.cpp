#include "classroom/demo_probe.hpp"

#include <time.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "run/configure.hpp"
#include "run/exit_codes.hpp"
#include "run/observers.hpp"
#include "run/runner.hpp"
#include "io/run_folder.hpp"
#include "io/scene.hpp"
#include "measure/health.hpp"

namespace chute {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

int probe_scene(const RunArgs& a, const ProbeOptions& o, nlohmann::json* summary_out) {
  Scene scene;
  ChuteConfig cfg;
  std::string dir;
  try {
    scene = Scene::from_file(a.scene, a.sets);
    cfg = chute_config(scene);
    dir = a.out.empty() ? "runs/probe-" + scene.name() : a.out;
    prepare_run_folder(dir, a.force);
  } catch (const std::exception& e) {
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
    const double cpu0 = thread_cpu_seconds();
    InitialState init = prepare_initial_state(scene, cfg, threads, log);
    std::unique_ptr<Engine> engine = make_engine(init, cfg, threads);
    Progress progress(scene.num("output.progress_interval"), a.quiet);
    Runner runner(*engine, cfg.stages, &progress);
    auto observers = make_observers(scene, cfg, dir);  // health checks and energy balance
    DemoSamplerOptions so;
    so.interval = std::max<std::int64_t>(1, std::llround(o.sample_interval / cfg.model.dt));
    so.bin_width = o.bin_width;
    so.blocks = o.blocks;
    if (o.live_series) so.live_csv = dir + "/series.live.csv";
    DemoSampler sampler(so);
    for (auto& ob : observers) runner.add(ob.get());
    runner.add(&sampler);
    const double cpu1 = thread_cpu_seconds();
    const RunOutcome outcome = runner.run();
    const double cpu_run = thread_cpu_seconds() - cpu1;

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
    sum["e_n"] = cfg.model.e_n;
    sum["dt"] = cfg.model.dt;
    sum["t_contact"] = cfg.t_contact;
    sum["n_c"] = cfg.t_contact / cfg.model.dt;
    sum["base_source"] = init.base_source;
    sum["base_build_s"] = init.base_build_s;
    sum["time"] = engine->time();
    sum["steps"] = engine->step();
    sum["wall_s"] = outcome.wall_s;
    sum["cpu_s"] = cpu_run;
    sum["cpu_s_total"] = thread_cpu_seconds() - cpu0;
    sum["particle_steps_per_s"] = outcome.particle_steps_per_s;
    // Per CPU second: the machine is shared, so wall time overstates the cost of a run.
    sum["particle_steps_per_cpu_s"] =
        cpu_run > 0 ? double(engine->grains().size()) * double(engine->step()) / cpu_run : 0.0;
    sum["energy"] = {{"gravity_work", engine->energy().gravity_work},
                     {"diss_sliding", engine->energy().diss_sliding},
                     {"diss_normal", engine->energy().diss_normal},
                     {"diss_tangential", engine->energy().diss_tangential}};
    {
      const Snapshot s = runner.snapshot();
      for (auto& ob : observers) ob->finish(s, sum);
      sampler.finish(s, sum);
    }
    write_text_atomic(dir + "/series.csv", sampler.series_csv());
    write_text_atomic(dir + "/summary.json", sum.dump(2) + "\n");
    if (summary_out) *summary_out = sum;
    return outcome.interrupted ? 3 : 0;
  } catch (...) {
    return report_failure(std::current_exception());
  }
}

}  // namespace chute
