#include "studies/reproduce/reproduce.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "io/run_folder.hpp"
#include "io/scene.hpp"
#include "io/scene_error.hpp"
#include "run/configure.hpp"
#include "studies/sweep/sweep_chain.hpp"
#include "studies/sweep/sweep_plan.hpp"
#include "studies/sweep/sweep_spec.hpp"

extern char** environ;

namespace chute {

namespace fs = std::filesystem;

const std::vector<FigureJob>& paper_figures() {
  static const std::vector<FigureJob> jobs = {
      {"2", "Fig. 2: phase diagram, θ_stop(H) by bisection (H = 5 … 50 d)", "fig02_phase_diagram.toml", "fig02-phase-diagram"},
      {"3-7a", "Figs. 3–7 (a): the effect of the angle (H = 50 d, θ = 26° down to 21°)", "fig03-07a_theta.toml", "fig03-07a-theta"},
      {"3-7b", "Figs. 3–7 (b): the effect of flow height (θ = 24°, H = 15 … 50 d)", "fig03-07b_height.toml", "fig03-07b-height"},
      {"3-7c", "Figs. 3–7 (c): the effect of grain stiffness (H = 20 d, θ = 24°)", "fig03-07c_stiffness.toml",
       "fig03-07c-stiffness"},
      {"8-9", "Figs. 8–9: the effect of grain friction (H = 20 d, θ = 27.5°)", "fig08-09_mu.toml", "fig08-09-mu"},
      {"10", "Fig. 10: ζ = ⟨χ⟩⟨Z_c⟩ against μ at θ = 27.5°, 24°, 26°", "fig08-10_mu.toml", "fig08-10-mu"},
      {"8-10k10", "Figs. 8–10 at θ = 27.5° at k0/10 (where the μ-paradox minimum moves)", "fig08-10_mu_k0-10.toml",
       "fig08-10-mu-k0-10"},
      {"validation", "Validation of adaptive stopping (adaptive run vs +300 τ)", "validation.toml", "validation"},
  };
  return jobs;
}

namespace {

// The durations of a point's stages: erase, the longest relaxation and measurement.
struct Durations {
  double erase = 0, relax = 0, measure = 0;  // the longest of each
  double relax_min = 0, measure_min = 0;     // no end condition is judged before these
};
Durations durations_of(const std::string& base, const std::vector<std::string>& sets) {
  Durations d;
  const ChuteConfig c = chute_config(Scene::from_file(base, sets));
  for (std::size_t i = 0; i < c.stages.size(); ++i) {
    const Stage& st = c.stages[i];
    if (st.name == "erase") d.erase = st.duration;
    else if (st.measure) {
      d.measure += st.duration;
      d.measure_min += st.min_duration;
    } else {
      d.relax += st.duration;
      d.relax_min += st.min_duration;
    }
  }
  return d;
}

double particles_of(const PointParams& p, const CostModel& m) {
  return double(p.n_flowing) + m.base_per_area_depth * p.base_depth * p.lx * p.ly;
}

double rate_of(const PointParams& p, const CostModel& m) { return m.rate * std::pow(p.k_n / m.k_ref, m.rate_exponent); }

// A bisection: runs per bracket (one at the steepest angle, one per halving, one to close it).
int bisection_runs(const BisectSpec& b) {
  return 2 + int(std::ceil(std::log2(std::max(1.0, (b.from - b.to) / b.width))));
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p, std::vector<std::string>& head) {
  std::ifstream f(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells(1);
    bool q = false;
    for (std::size_t i = 0; i < l.size(); ++i) {
      const char c = l[i];
      if (q && c == '"' && i + 1 < l.size() && l[i + 1] == '"') cells.back() += '"', ++i;
      else if (c == '"') q = !q;
      else if (c == ',' && !q) cells.emplace_back();
      else cells.back() += c;
    }
    return cells;
  };
  if (!std::getline(f, line)) return rows;
  head = split(line);
  while (std::getline(f, line)) rows.push_back(split(line));
  return rows;
}

std::string hours(double s) {
  char b[32];
  if (s < 5400) std::snprintf(b, sizeof b, "%.0f min", s / 60);
  else std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

std::string run_capture(const std::string& cmd) {
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

volatile pid_t g_child = 0;
// A stop request goes to the running sweep (which checkpoints its runs and exits with code 3);
// a Ctrl-C at a terminal reaches it directly, as it shares our process group.
extern "C" void on_stop(int sig) {
  if (sig == SIGTERM && g_child > 0) ::kill(g_child, SIGTERM);
}

}  // namespace

double estimate_sweep_seconds(const std::string& sweep_file, const std::string& fidelity, const std::string& out_dir,
                              const AdaptiveCost& c) {
  SweepSpec s = SweepSpec::from_file(sweep_file, fidelity == "paper" ? "paper" : "");
  link_chains(s, out_dir);
  const CostModel m;
  const std::vector<PointPlan> plans = plan_sweep(s, out_dir, false, 1, m);
  double total = 0;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const PointPlan& pl = plans[i];
    if (pl.action == PointAction::Skip || pl.action == PointAction::Invalid || !(pl.params.dt > 0)) continue;
    const Durations d = durations_of(s.base_scene, s.points[i].sets);
    double t;
    if (s.bisect.enabled) {
      int done = 0;  // runs of this bracket finished before
      std::error_code ec;
      if (fs::is_directory(out_dir, ec))
        for (auto& e : fs::directory_iterator(out_dir, ec))
          if (e.path().filename().string().rfind(s.points[i].name + "_", 0) == 0 && summary_complete(e.path().string())) ++done;
      t = d.erase + std::max(0, bisection_runs(s.bisect) - done) * std::min(c.decide, d.relax);
    } else {
      const bool warm = s.points[i].parent >= 0;
      // The typical time, but never under the stage's minimum nor over its longest.
      const auto bounded = [](double typical, double lo, double hi) { return std::min(std::max(typical, lo), hi); };
      t = (warm ? 0.0 : d.erase) + bounded(warm ? c.relax_warm : c.relax_fresh, d.relax_min, d.relax) +
          bounded(c.measure, d.measure_min, d.measure);
    }
    total += particles_of(pl.params, m) * (t / pl.params.dt) / rate_of(pl.params, m);
  }
  return total;
}

std::string reproduction_report(const ReproduceOptions& o, const std::vector<FigureJob>& jobs) {
  std::ostringstream md;
  md << "# Reproduction of the paper's figures (`chutelab reproduce --fidelity " << o.fidelity << "`)\n\n"
     << "Every figure from runs that reached their steady state: continuation chains, adaptive stopping "
        "(docs/measurements.md), θ_stop by bisection (docs/sweeps.md). A run whose relaxation reached its "
        "longest duration counts when the trend test passes over its whole measured window (`settled = "
        "steady_measured`); otherwise (`settled = not_relaxed`) it is drawn hollow and left out of every verdict.\n\n";
  std::map<std::string, std::vector<const FigureJob*>> by_folder;
  std::vector<std::string> order;
  for (const auto& j : jobs) {
    if (!by_folder.count(j.folder)) order.push_back(j.folder);
    by_folder[j.folder].push_back(&j);
  }
  for (const auto& folder : order) {
    const fs::path dir = fs::path(o.out) / folder;
    for (const auto* j : by_folder[folder]) md << "## " << j->title << "\n\n";
    md << "Sweep `" << by_folder[folder].back()->sweep_file << "`, folder `" << folder << "/`.\n\n";
    std::vector<std::string> head;
    const auto rows = read_csv(dir / "table.csv", head);
    if (rows.empty()) {
      md << "Not run yet (or still running: rerun `chutelab reproduce` to continue it).\n\n";
      continue;
    }
    auto col = [&](const std::string& n) { return long(std::find(head.begin(), head.end(), n) - head.begin()); };
    const long c_status = col("status"), c_settled = col("settled"), c_flow = col("flow"), c_fid = col("fidelity"),
               c_cpu = col("cpu_s"), c_wall = col("wall_s");
    std::map<std::string, int> regimes;
    double cpu = 0, wall = 0;
    for (const auto& r : rows) {
      auto cell = [&](long c) { return c >= 0 && std::size_t(c) < r.size() ? r[std::size_t(c)] : std::string(); };
      std::string k = cell(c_status);
      if (k == "ok") k = !cell(c_settled).empty() ? cell(c_settled) : cell(c_flow);
      ++regimes[k];
      try {
        cpu += cell(c_cpu).empty() ? 0.0 : std::stod(cell(c_cpu));
        wall += cell(c_wall).empty() ? 0.0 : std::stod(cell(c_wall));
      } catch (const std::exception&) {
      }
    }
    if (c_fid >= 0 && std::size_t(c_fid) < rows.front().size()) md << "Fidelity: " << rows.front()[std::size_t(c_fid)] << ".\n\n";
    std::string counts;
    for (auto& [k, n] : regimes) counts += (counts.empty() ? " " : ", ") + std::to_string(n) + " " + k;
    md << rows.size() << " runs:" << counts << ". Cost: " << hours(cpu) << " of CPU, " << hours(wall) << " of run wall time (summed over runs).\n\n";
    std::error_code ec;
    std::vector<std::string> pngs;
    if (fs::is_directory(dir / "plots", ec))
      for (auto& e : fs::directory_iterator(dir / "plots", ec))
        if (e.path().extension() == ".png") pngs.push_back(e.path().filename().string());
    std::sort(pngs.begin(), pngs.end());
    for (auto& p : pngs) md << "![" << p << "](" << folder << "/plots/" << p << ")\n";
    if (!pngs.empty()) md << "\n";
  }
  md << "## The paper's statements, checked\n\n";
  if (fs::is_regular_file(o.check_script))
    md << run_capture("python3 " + quoted(o.check_script) + " " + quoted(o.out) + " --layout converged 2>&1") << "\n";
  else
    md << "(scripts/reproduction_check.py not found at " << o.check_script << ": run it on " << o.out
       << " with --layout converged)\n";
  const fs::path val = fs::path(o.check_script).parent_path() / "validation_table.py";
  if (fs::is_regular_file(fs::path(o.out) / "validation" / "table.csv") && fs::is_regular_file(val))
    md << "\n## Validation of adaptive stopping\n\n" << run_capture("python3 " + quoted(val.string()) + " " +
                                                                   quoted((fs::path(o.out) / "validation").string()) + " 2>&1");
  return md.str();
}

int reproduce(const ReproduceOptions& opt) {
  ReproduceOptions o = opt;
  if (o.fidelity != "fast" && o.fidelity != "paper")
    throw SceneError("--fidelity", "value \"" + o.fidelity + "\" is not allowed; allowed: fast, paper");
  if (o.out.empty()) o.out = "reproduction-" + o.fidelity;
  std::vector<FigureJob> jobs;
  for (const auto& f : paper_figures())
    if (o.figures.empty() ? f.id != "validation" : std::count(o.figures.begin(), o.figures.end(), f.id) > 0)
      jobs.push_back(f);
  for (const auto& id : o.figures)
    if (std::none_of(paper_figures().begin(), paper_figures().end(), [&](auto& f) { return f.id == id; }))
      throw SceneError("--figures", "value \"" + id + "\" is not a figure; allowed: 2, 3-7a, 3-7b, 3-7c, 8-9, 10, 8-10k10, validation");
  for (const auto& j : jobs)
    if (!fs::is_regular_file(fs::path(o.sweeps_dir) / j.sweep_file))
      throw SceneError("--sweeps", "folder '" + o.sweeps_dir + "' has no " + j.sweep_file);
  // In order of cost, cheapest first (8-9 before 10, which reuses it).
  std::vector<std::pair<double, FigureJob>> priced;
  for (const auto& j : jobs)
    priced.emplace_back(estimate_sweep_seconds((fs::path(o.sweeps_dir) / j.sweep_file).string(), o.fidelity,
                                               (fs::path(o.out) / j.folder).string()),
                        j);
  std::stable_sort(priced.begin(), priced.end(), [](auto& a, auto& b) { return a.first < b.first; });
  if (o.dry_run || !o.quiet) {
    std::printf("reproduce --fidelity %s -> %s (%d run(s) at once); estimated with the adaptive protocol:\n", o.fidelity.c_str(),
                o.out.c_str(), o.jobs);
    double total = 0;
    for (auto& [t, j] : priced) {
      std::printf("  %-9s %-28s %10s of CPU  %s\n", j.id.c_str(), j.sweep_file.c_str(), hours(t).c_str(), j.title.c_str());
      total += t;
    }
    std::printf("  total %s of CPU, about %s of wall time with %d at once\n", hours(total).c_str(),
                hours(total / std::max(1, o.jobs)).c_str(), o.jobs);
  }
  if (o.dry_run) return 0;
  fs::create_directories(o.out);
  struct sigaction sa {}, old_int {}, old_term {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, &old_int);
  ::sigaction(SIGTERM, &sa, &old_term);
  int rc = 0;
  for (auto& [t, j] : priced) {
    std::vector<std::string> args = {o.exe, "sweep", (fs::path(o.sweeps_dir) / j.sweep_file).string(), "--out",
                                     (fs::path(o.out) / j.folder).string(), "--jobs", std::to_string(o.jobs),
                                     "--threads", "1"};
    if (o.fidelity == "paper") args.insert(args.end(), {"--fidelity", "paper"});
    if (o.quiet) args.push_back("--quiet");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (!o.quiet) std::printf("figure %s: %s\n", j.id.c_str(), j.title.c_str()), std::fflush(stdout);
    pid_t pid = 0;
    int st = 0;
    if (::posix_spawn(&pid, o.exe.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
      std::fprintf(stderr, "error: cannot run %s\n", o.exe.c_str());
      rc = 1;
      continue;
    }
    g_child = pid;
    while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
    }
    g_child = 0;
    const int code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    if (code == 3) {
      rc = 3;
      break;
    }
    if (code != 0) rc = 1;
  }
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  write_text_atomic(o.out + "/reproduction.md", reproduction_report(o, jobs));
  std::printf("wrote %s/reproduction.md%s\n", o.out.c_str(), rc == 3 ? " (interrupted: rerun to continue)" : "");
  return rc;
}

}  // namespace chute
