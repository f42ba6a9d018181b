// Subcommands demo (the classroom μ-paradox demonstration) and demo-probe (one run with the
// demo sampler: the measuring tool of the demo's fidelity search, docs/demo.md).
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "classroom/demo_driver.hpp"
#include "classroom/demo_probe.hpp"

namespace chute {

namespace {
double num(const nlohmann::json& j, const char* k) {
  return j.is_object() && j.contains(k) && j[k].is_number() ? j[k].get<double>() : NAN;
}

// One line per run: the profile module's depth averages (what the demo reports) and the demo
// sampler's (a second estimate, with the drift between the halves of the window).
void print_probe_line(const nlohmann::json& s) {
  const nlohmann::json none;
  const auto& a = s.value("averages", none);
  const auto& e = s.value("averages_err", none);
  const auto& ds = s.value("demo_sampler", none);
  const auto& da = ds.value("averages", none);
  const auto& de = ds.value("averages_err", none);
  const auto& dd = ds.value("averages_drift", none);
  std::printf("mu=%.3g theta=%.3g k_n=%.4g n_c=%.3g box=%gx%g H=%g t=%.0f regime=%s | profiles: vx=%.4f+-%.4f "
              "T=%.5f+-%.5f Zc=%.4f+-%.4f chi=%.4f+-%.4f zeta=%.4f phi=%.4f | sampler: vx=%.4f+-%.4f (drift %+.1f%%) "
              "T=%.5f+-%.5f (drift %+.1f%%) Zc=%.4f chi=%.4f | cpu=%.1fs wall=%.1fs %.3g p-steps/cpu-s\n",
              num(s, "mu"), num(s, "theta_deg"), num(s, "k_n"), num(s, "n_c"), num(s["box"], "lx"),
              num(s["box"], "ly"), num(s, "H_nominal"), num(s, "time"), s.value("regime", std::string("?")).c_str(),
              num(a, "vx"), num(e, "vx"), num(a, "T"), num(e, "T"), num(a, "Zc"), num(e, "Zc"), num(a, "chi"),
              num(e, "chi"), num(a, "zeta"), num(a, "phi"), num(da, "vx"), num(de, "vx"), 100 * num(dd, "vx"),
              num(da, "T"), num(de, "T"), 100 * num(dd, "T"), num(da, "Zc"), num(da, "chi"), num(s, "cpu_s"),
              num(s, "wall_s"), num(s, "particle_steps_per_cpu_s"));
  std::fflush(stdout);
}
}  // namespace

void add_demo_commands(CLI::App& app) {
  auto d = std::make_shared<DemoArgs>();
  auto* demo = app.add_subcommand(
      "demo", "The classroom demo: the mu paradox, several friction coefficients side by side (docs/demo.md)");
  demo->add_option("file", d->file, "Demo file (default: scenes/demo/mu_paradox.toml)")->check(CLI::ExistingFile);
  demo->add_option("--out,-o", d->out, "Demo folder (default: runs/demo)");
  demo->add_option("--set,-s", d->sets, "Override a scene key for every run: key=value (repeatable)");
  add_jobs(demo, d->parallel, "Runs at once (default: demo.parallel)");
  add_deprecated_int(demo, "--parallel,-p", d->parallel, "-J/--jobs", int_range(1, 1024));
  demo->add_option("--progress-interval", d->progress_interval, "Wall seconds between progress lines")
      ->check(positive());
  demo->add_flag("--no-render", [d](std::int64_t) { d->render = false; }, "Numbers, table and summary only");
  demo->add_flag("--force", d->force, "Overwrite an existing demo folder");
  demo->add_flag("--quiet,-q", d->quiet, "Print nothing (the summary is in DIR/summary.txt)");
  demo->callback([d] { std::exit(run_demo(*d)); });

  struct ProbeArgs {
    RunArgs run;
    ProbeOptions opt;
  };
  auto p = std::make_shared<ProbeArgs>();
  p->run.threads = 1;
  auto* probe = app.add_subcommand(
      "demo-probe", "Run a scene with the demo sampler: time-averaged <V_x>, <T>, <Z_c>, <chi> with block errors");
  probe->add_option("scene", p->run.scene, "Scene file (TOML)")->required()->check(CLI::ExistingFile);
  probe->add_option("--out,-o", p->run.out, "Run folder (default: runs/probe-<scene name>)");
  probe->add_option("--set,-s", p->run.sets, "Override a scene key: key=value (repeatable)");
  add_threads(probe, p->run.threads, "OpenMP threads (default 1)");
  probe->add_option("--sample-interval", p->opt.sample_interval, "Time between samples, sqrt(d/g)")
      ->check(positive());
  probe->add_option("--blocks", p->opt.blocks, "Blocks of the standard errors")->check(int_range(2, 1000));
  probe->add_flag("--live-series", p->opt.live_series, "Append each sample to DIR/series.live.csv as it is taken");
  probe->add_flag("--force", p->run.force, "Overwrite an existing run folder");
  probe->add_flag("--quiet,-q", p->run.quiet, "No progress output");
  probe->callback([p] {
    nlohmann::json s;
    const int rc = probe_scene(p->run, p->opt, &s);
    if (rc == 0) print_probe_line(s);
    std::exit(rc);
  });
}

}  // namespace chute
