// `chutelab tradeoff SCENE.toml`: the speed–accuracy study of one scene. The reference fidelity
// and, one axis at a time, cheaper k_n, n_c, box and averaging time run as sweep points (child
// `chutelab run`s, --jobs at a time, resumable, failed runs reported); their deviations from the
// reference go to DIR/tradeoff.csv, the terminal and DIR/plots/pareto.png. docs/accuracy.md.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "run/exit_codes.hpp"
#include "studies/sweep/sweep_exec.hpp"
#include "studies/sweep/sweep_plan.hpp"
#include "studies/tradeoff/tradeoff_plan.hpp"
#include "studies/tradeoff/tradeoff_plots.hpp"
#include "studies/tradeoff/tradeoff_table.hpp"
#include "io/run_folder.hpp"

namespace chute {

namespace fs = std::filesystem;

namespace {

struct TradeoffArgs {
  std::string scene, out;
  std::string axes = "k_n,n_c,box,t_avg";
  TradeoffOptions o;
  int jobs = 1, threads = 1;
  bool dry_run = false, force = false, quiet = false;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> v;
  std::size_t a = 0;
  while (a <= s.size()) {
    const std::size_t b = s.find(',', a);
    const std::string item = s.substr(a, b == std::string::npos ? std::string::npos : b - a);
    if (!item.empty()) v.push_back(item);
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return v;
}

void print_plan(const char* what, const SweepSpec& s, const std::vector<PointPlan>& plans, double* total) {
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const PointPlan& p = plans[i];
    if (p.action == PointAction::Invalid) {
      std::printf("  %-10s %-24s INVALID  %s\n", what, s.points[i].name.c_str(), p.error.c_str());
      continue;
    }
    const bool runs = p.action == PointAction::Run || p.action == PointAction::Resume;
    if (runs) *total += p.est_wall_s;
    std::printf("  %-10s %-24s %-7s N %6zu  k_n %-8.3g dt %-9.3g box %5.3g x %-5.3g t %-6.4g est. %7.1f s%s%s\n", what,
                s.points[i].name.c_str(), to_string(p.action), p.params.n_flowing, p.params.k_n, p.params.dt,
                p.params.lx, p.params.ly, p.params.t_total, p.est_wall_s, p.note.empty() ? "" : "  ", p.note.c_str());
  }
}

// Runs the planned points of one spec; returns the results.
std::vector<PointResult> run_spec(const SweepSpec& s, const std::vector<PointPlan>& plans, const TradeoffArgs& a,
                                  const std::string& out) {
  std::vector<PointResult> results = initial_results(s, plans, out);
  for (std::size_t i = 0; i < plans.size(); ++i)
    if (plans[i].action == PointAction::Invalid)
      std::fprintf(stderr, "error: point %s: %s\n", s.points[i].name.c_str(), plans[i].error.c_str());
  const ExecOptions opts{self_executable(), out, a.threads};
  auto started = [&](std::size_t i) {
    if (!a.quiet) std::printf("start %s%s%s\n", s.points[i].name.c_str(), plans[i].note.empty() ? "" : ": ", plans[i].note.c_str());
    std::fflush(stdout);
  };
  auto done = [&](std::size_t i) {
    const PointResult& r = results[i];
    if (!a.quiet || r.status != "ok")
      std::printf("%s: %s%s%s\n", s.points[i].name.c_str(), r.status.c_str(),
                  r.status == "ok" ? (" in " + std::to_string(r.summary.value("wall_s", 0.0)).substr(0, 6) + " s").c_str() : "",
                  r.error.empty() ? "" : (" - " + r.error).c_str());
    std::fflush(stdout);
  };
  run_points_locally(s, plans, opts, std::size_t(a.jobs), results, started, done);
  return results;
}

nlohmann::json manifest(const TradeoffPlan& p, const TradeoffArgs& a) {
  nlohmann::json pts = nlohmann::json::array();
  for (std::size_t i = 0; i < p.points.size(); ++i)
    pts.push_back({{"point", p.points[i].name}, {"axis", p.points[i].axis}, {"setting", p.points[i].setting},
                   {"overrides", p.ladder.points[i].sets}});
  nlohmann::json prep = nlohmann::json::array();
  for (auto& pt : p.prepare.points) prep.push_back({{"point", pt.name}, {"overrides", pt.sets}});
  return {{"version", CHUTELAB_VERSION}, {"scene", p.scene},        {"axes", a.o.axes},
          {"k_n", a.o.k_n},              {"n_c", a.o.n_c},          {"box", a.o.box},
          {"t_avg", a.o.t_avg},          {"prepare", a.o.prepare},  {"prepare_k_n", a.o.prepare_k_n},
          {"prepare_n_c", a.o.prepare_n_c}, {"relax", p.t_relax},   {"threads_per_run", a.threads},
          {"points", pts},               {"preparation_runs", prep}};
}

int run_tradeoff(TradeoffArgs a) {
  a.o.axes = split(a.axes);
  TradeoffPlan plan;
  try {
    plan = plan_tradeoff(a.scene, a.o, "", false);  // the folder is known once the scene's name is
  } catch (const SceneError& e) {
    throw InputError(a.scene + ": " + e.what());
  }
  const std::string out = a.out.empty() ? "tradeoffs/" + plan.name : a.out;
  const bool warm = !plan.prepare.points.empty();
  const CostModel cost;

  std::vector<PointPlan> prep_plans = plan_sweep(plan.prepare, out, a.force, a.threads, cost);
  if (a.dry_run) {
    // Before the preparation runs exist the ladder points are checked without their initial state.
    const std::vector<PointPlan> plans = plan_sweep(plan.ladder, out, a.force, a.threads, cost);
    std::printf("tradeoff %s: %zu fidelities%s -> %s\n", plan.name.c_str(), plan.points.size(),
                warm ? (", warm start from " + std::to_string(plan.prepare.points.size()) + " preparation run(s)").c_str() : "",
                out.c_str());
    double total = 0;
    print_plan("prepare", plan.prepare, prep_plans, &total);
    print_plan("fidelity", plan.ladder, plans, &total);
    std::printf("  about %.0f core-seconds in all at %d thread(s) per run (sweep cost model; runs on a busy machine take longer)\n",
                total * a.threads, a.threads);
    for (auto& p : prep_plans) if (p.action == PointAction::Invalid) return 2;
    for (auto& p : plans) if (p.action == PointAction::Invalid) return 2;
    return 0;
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "error: cannot create the study folder '%s': %s\n", out.c_str(), ec.message().c_str());
    return 2;
  }
  install_stop_handlers();
  if (warm) {
    const std::vector<PointResult> prep = run_spec(plan.prepare, prep_plans, a, out);
    for (std::size_t i = 0; i < prep.size(); ++i)
      if (prep[i].status != "ok") {
        std::fprintf(stderr, "error: preparation run %s: %s%s\n", plan.prepare.points[i].name.c_str(),
                     prep[i].status.c_str(), prep[i].error.empty() ? "" : (" - " + prep[i].error).c_str());
        return stop_requested() ? 3 : 1;
      }
    plan = plan_tradeoff(a.scene, a.o, out, true);
  }
  write_text_atomic(out + "/tradeoff.json", manifest(plan, a).dump(2) + "\n");
  // A preparation run that ran now gives new initial states: the fidelities started from the
  // old ones (same scene text, same initial_state path) are stale and rerun.
  bool prepared_now = false;
  for (auto& p : prep_plans) prepared_now = prepared_now || p.action != PointAction::Skip;
  std::vector<PointPlan> plans = plan_sweep(plan.ladder, out, a.force || prepared_now, a.threads, cost);
  if (prepared_now && !a.force)
    for (auto& p : plans)
      if (p.action == PointAction::Run) p.note = "its preparation run ran again; rerun from scratch";
  const std::vector<PointResult> results = run_spec(plan.ladder, plans, a, out);

  const std::vector<TradeoffRow> rows = tradeoff_rows(plan, results, out);
  write_text_atomic(out + "/tradeoff.csv", tradeoff_table(rows).csv());
  std::string note;
  draw_tradeoff_plots(rows, "speed-accuracy study of " + plan.name, out, &note);
  std::printf("\n%s", tradeoff_text(rows).c_str());
  std::size_t ok = 0;
  for (auto& r : results) ok += r.status == "ok";
  std::printf("tradeoff %s: %zu of %zu fidelities ok; table %s/tradeoff.csv%s\n", plan.name.c_str(), ok,
              results.size(), out.c_str(), note.empty() ? (", plot " + out + "/plots/pareto.png").c_str() : "");
  if (!note.empty()) std::printf("note: %s\n", note.c_str());
  if (stop_requested()) return 3;
  return ok == results.size() ? 0 : 1;
}

}  // namespace

void add_tradeoff_command(CLI::App& app) {
  auto a = std::make_shared<TradeoffArgs>();
  auto* c = app.add_subcommand("tradeoff", "Speed-accuracy study: one scene at a ladder of fidelities, deviations from the reference");
  c->add_option("scene", a->scene, "Scene file (TOML)")->required();
  c->add_option("--axes", a->axes, "Axes varied one at a time: any of k_n,n_c,box,t_avg");
  c->add_option("--out,-o", a->out, "Study folder (default: tradeoffs/<scene name>)");
  add_jobs(c, a->jobs, "Runs at once");
  add_threads(c, a->threads, "OpenMP threads of each run (default 1)");
  add_deprecated_int(c, "--threads-per-run,-t", a->threads, "-j/--threads", int_range(1, 1024));
  c->add_option("--k-n", a->o.k_n, "Stiffness ladder, mg/d; the first is the reference's")->delimiter(',');
  c->add_option("--n-c", a->o.n_c, "Steps-per-contact ladder (dt = t_c/n_c); the first is the reference's")->delimiter(',');
  c->add_option("--box", a->o.box, "Box ladder: fractions of the scene's base area; the first is the reference's")->delimiter(',');
  c->add_option("--t-avg", a->o.t_avg, "Averaging-time ladder: fractions of the scene's; the first is the reference's")->delimiter(',');
  c->add_option("--prepare", a->o.prepare, "Warm start: relax each box size this long with soft grains first (0 = no)");
  c->add_option("--prepare-k-n", a->o.prepare_k_n, "Stiffness of the preparation runs (default: the scene's)");
  c->add_option("--prepare-n-c", a->o.prepare_n_c, "Steps per contact of the preparation runs");
  c->add_option("--relax", a->o.relax, "Relaxation time of every fidelity's run (default: the scene's)");
  c->add_flag("--dry-run,-n", a->dry_run, "Validate every run and print what would run and its cost");
  c->add_flag("--rerun", a->force, "Rerun every run from scratch, finished ones too (their folders are overwritten)");
  add_deprecated_flag(c, "--force", a->force, "--rerun");
  c->add_flag("--quiet,-q", a->quiet, "Only failures and the table");
  c->callback([a] {
    try {
      std::exit(run_tradeoff(*a));
    } catch (...) {  // a file the study itself could not write, ...
      std::exit(report_failure(std::current_exception()));
    }
  });
}

}  // namespace chute
