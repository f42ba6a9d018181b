#include "classroom/demo_probe.hpp"

#include <time.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "io/run_folder.hpp"
#include "run/exit_codes.hpp"
#include "run/observers.hpp"
#include "run/run.hpp"

namespace chute {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

int probe_scene(const RunArgs& a, const ProbeOptions& o, nlohmann::json* summary_out) {
  try {
    const double cpu0 = thread_cpu_seconds();
    RunOptions ro;
    ro.default_prefix = "runs/probe-";
    ro.stage_judge = false;  // the probe measures whole stages
    ro.checkpoints = false;
    ro.final_state = false;
    Run run(a, ro);  // the scene's observers: health checks and energy balance
    const ChuteConfig& cfg = run.config();
    DemoSamplerOptions so;
    so.interval = std::max<std::int64_t>(1, std::llround(o.sample_interval / cfg.model.dt));
    so.blocks = o.blocks;
    if (o.live_series) so.live_csv = run.dir() + "/series.live.csv";
    const ProfileOptions po = profile_options(run.scene(), cfg, so.interval);  // the profile module's bins
    DemoSampler sampler(so, LayerEstimator(po.sampler, po.est));
    run.add(&sampler);
    const double cpu1 = thread_cpu_seconds();
    double cpu_run = 0;
    run.on_steps_done([&](const RunOutcome&) { cpu_run = thread_cpu_seconds() - cpu1; });
    run.on_summary([&](nlohmann::json& sum) {
      const Engine& e = run.engine();
      sum["n_c"] = cfg.t_contact / cfg.model.dt;
      sum["cpu_s"] = cpu_run;  // of the calling thread, on which the engine runs at one thread
      sum["cpu_s_total"] = thread_cpu_seconds() - cpu0;
      // Per CPU second: the machine is shared, so wall time overstates the cost of a run.
      sum["particle_steps_per_cpu_s"] =
          cpu_run > 0 ? double(e.grains().size()) * double(e.step()) / cpu_run : 0.0;
      sum["energy"] = {{"gravity_work", e.energy().gravity_work},
                       {"diss_sliding", e.energy().diss_sliding},
                       {"diss_normal", e.energy().diss_normal},
                       {"diss_tangential", e.energy().diss_tangential}};
      write_text_atomic(run.dir() + "/series.csv", sampler.series_csv());
    });
    const RunResult r = run.execute();
    if (summary_out && r.status == RunStatus::Done) *summary_out = r.summary;
    return report_result(r);
  } catch (...) {
    return report_failure(std::current_exception());
  }
}

}  // namespace chute
