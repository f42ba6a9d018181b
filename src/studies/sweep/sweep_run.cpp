// The sweep study: plan, lock the folder, run every point (locally or over MPI ranks), gather
// the table and the figure's data (`chutelab sweep`, docs/sweeps.md).
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <memory>
#include <thread>

#include "studies/sweep/sweep_run.hpp"
#include "studies/sweep/sweep_bisect.hpp"
#include "studies/sweep/sweep_chain.hpp"
#include "studies/sweep/sweep_exec.hpp"
#include "studies/sweep/sweep_figures.hpp"
#include "studies/sweep/sweep_mpi.hpp"
#include "studies/sweep/sweep_plan.hpp"
#include "studies/sweep/sweep_table.hpp"
#include "io/run_folder.hpp"

namespace chute {

namespace fs = std::filesystem;

namespace {

std::string hours(double s) {
  char b[32];
  if (s < 90) std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 5400) std::snprintf(b, sizeof b, "%.1f min", s / 60);
  else std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

void print_plan(const SweepSpec& s, const std::vector<PointPlan>& plans, const std::string& out, int jobs,
                int threads, const CostModel& cost) {
  std::printf("sweep %s: %zu point(s), figure %s\n  fidelity %s\n  base scene %s\n  output %s\n", s.name.c_str(),
              s.points.size(), to_string(s.figure), s.fidelity_text().c_str(), s.base_scene.c_str(), out.c_str());
  std::printf("  %-28s %-8s %8s %10s %7s %10s %10s\n", "point", "action", "N_flow", "dt", "t", "steps", "est. wall");
  double total = 0, longest = 0;
  std::size_t todo = 0;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const PointPlan& p = plans[i];
    if (p.action == PointAction::Invalid) {
      std::printf("  %-28s %-8s %s\n", s.points[i].name.c_str(), "INVALID", p.error.c_str());
      continue;
    }
    const bool runs = p.action == PointAction::Run || p.action == PointAction::Resume;
    if (runs) {
      ++todo;
      total += p.est_wall_s;
      longest = std::max(longest, p.est_wall_s);
    }
    std::printf("  %-28s %-8s %8zu %10.3g %7.4g %10.3g %10s%s%s\n", s.points[i].name.c_str(), to_string(p.action),
                p.params.n_flowing, p.params.dt, p.params.t_total, p.params.dt > 0 ? p.params.t_total / p.params.dt : 0.0,
                hours(p.est_wall_s).c_str(), p.note.empty() ? "" : "  ", p.note.c_str());
  }
  std::printf("  to run: %zu point(s), %s of runs at %d thread(s) each; with %d at once about %s of wall time\n", todo,
              hours(total).c_str(), threads, jobs, hours(std::max(total / std::max(1, jobs), longest)).c_str());
  std::printf("  (cost model: %.3g particle-steps/s per thread at k_n = %.3g, x (k_n/%.3g)^%.2f, full stage durations;"
              " runs that end early cost less)\n",
              cost.rate, cost.k_ref, cost.k_ref, cost.rate_exponent);
}

// One sweep at a time per folder: an exclusive lock held while the sweep runs.
int lock_folder(const std::string& dir) {
  const int fd = ::open((dir + "/.sweep.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0 || ::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (fd >= 0) ::close(fd);
    return -1;
  }
  return fd;
}

nlohmann::json manifest(const SweepSpec& s, int threads) {
  nlohmann::json pts = nlohmann::json::array();
  for (auto& p : s.points) pts.push_back({{"point", p.name}, {"overrides", p.sets}});
  return {{"version", CHUTELAB_VERSION}, {"sweep_file", s.path},  {"name", s.name},
          {"figure", to_string(s.figure)}, {"fidelity", s.fidelity_text()}, {"base_scene", s.base_scene},
          {"threads_per_run", threads}, {"points", pts}};
}

// A sweep with [bisect]: its brackets (sweep_bisect.hpp), then the table and the figure of the
// runs it made, theta_stop.csv and the fit.
int run_bisection_sweep(const SweepSpec& spec, const ExecOptions& opts, int jobs, bool force, bool quiet,
                        const std::string& out) {
  const BisectRun r = run_bisections(spec, opts, std::size_t(jobs), force, [&](const std::string& line) {
    if (!quiet) std::printf("%s\n", line.c_str()), std::fflush(stdout);
  });
  write_text_atomic(out + "/table.csv", build_table(r.runs, r.plans, r.results).csv());
  if (const std::string cmp = compare_csv(r.runs, r.results); !cmp.empty()) write_text_atomic(out + "/compare.csv", cmp);
  write_bisection_outputs(spec, r, out);  // before the figure: the plot draws the fit
  std::string note;
  make_sweep_figures(r.runs, r.plans, r.results, out, &note);
  write_bisection_outputs(spec, r, out);  // theta_stop.csv with the brackets' status (the figure wrote its own)
  std::size_t closed = 0, failed = 0;
  for (auto& b : r.brackets) closed += b.status() == "bracketed";
  for (auto& res : r.results) failed += res.status == "failed" || res.status == "invalid";
  std::printf("sweep %s: %zu of %zu brackets closed, %zu runs (%zu failed); %s/theta_stop.csv, theta_stop_fit.json\n",
              spec.name.c_str(), closed, r.brackets.size(), r.results.size(), failed, out.c_str());
  if (stop_requested()) return 3;
  return failed == 0 ? 0 : 1;
}

// --collect: the table, figure data and plots of what has finished (a running sweep's folder
// too: its own table comes only at its end), without running or locking anything.
int collect_finished(const SweepSpec& spec, const std::vector<PointPlan>& plans, const ExecOptions& opts,
                     const std::string& out) {
  if (!fs::is_directory(out)) {
    std::fprintf(stderr, "error: --collect: no sweep folder '%s'\n", out.c_str());
    return 2;
  }
  if (spec.bisect.enabled) {  // replay the finished runs' verdicts, start nothing
    const BisectRun r = run_bisections(spec, opts, 1, false, [](const std::string&) {}, true);
    write_text_atomic(out + "/table.csv", build_table(r.runs, r.plans, r.results).csv());
    write_bisection_outputs(spec, r, out);
    make_sweep_figures(r.runs, r.plans, r.results, out, nullptr);
    write_bisection_outputs(spec, r, out);
    std::printf("collected %zu finished runs of %zu brackets into %s\n", r.results.size(), r.brackets.size(), out.c_str());
    return 0;
  }
  std::vector<PointResult> results = initial_results(spec, plans, out);
  std::size_t done = 0;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    if (plans[i].action == PointAction::Run || plans[i].action == PointAction::Resume) results[i].error = "not finished yet";
    done += plans[i].action == PointAction::Skip;
  }
  // Only the finished points go into the table and figures.
  SweepSpec part = spec;
  std::vector<PointPlan> part_plans;
  std::vector<PointResult> part_results;
  part.points.clear();
  std::vector<long> index(plans.size(), -1);  // a finished point's index in `part`
  for (std::size_t i = 0; i < plans.size(); ++i)
    if (plans[i].action == PointAction::Skip) {
      index[i] = long(part.points.size());
      part.points.push_back(spec.points[i]);
      part_plans.push_back(plans[i]);
      part_results.push_back(results[i]);
    }
  for (auto& p : part.points)
    if (p.parent >= 0) p.parent = index[std::size_t(p.parent)];
  part.chains.clear();
  write_text_atomic(out + "/table.csv", build_table(part, part_plans, part_results).csv());
  if (const std::string cmp = compare_csv(part, part_results); !cmp.empty()) write_text_atomic(out + "/compare.csv", cmp);
  make_sweep_figures(part, part_plans, part_results, out, nullptr);
  std::printf("collected %zu of %zu points (finished) into %s/table.csv\n", done, plans.size(), out.c_str());
  return 0;
}

}  // namespace

int run_sweep(const SweepArgs& a) {
  if (!mpi_built())
    if (const char* r = std::getenv("OMPI_COMM_WORLD_RANK"); r && std::string(r) != "0") {
      // Under mpirun without MPI support: rank 0 runs the whole sweep locally, the others idle.
      std::fprintf(stderr, "note: this chutelab is built without MPI; rank %s leaves the sweep to rank 0\n", r);
      return 0;
    }
  MpiSession mpi;  // MPI_Init only under mpirun
  const bool root = mpi.rank() == 0;
  SweepSpec spec;
  try {
    spec = SweepSpec::from_file(a.file, a.fidelity);
  } catch (const SceneError& e) {
    if (root) std::fprintf(stderr, "error: sweep file %s: %s\n", a.file.c_str(), e.what());
    return 2;
  }
  const std::string out = a.out.empty() ? "sweeps/" + spec.name + "-" + spec.fidelity.preset +
                                              (spec.fidelity.adjusted ? "-adjusted" : "")
                                        : a.out;
  link_chains(spec, out);  // every rank alike: a chain's points start from their parent's final state
  const bool distributed = mpi.active() && mpi.size() > 1;
  const int at_once = distributed ? 1 : a.jobs;
  int threads = a.threads;
  if (threads <= 0) {
    const int cores = usable_cores();
    // Under mpirun, ranks bound to cores see only their own; unbound ranks share the host's.
    const bool bound = distributed && cores < int(std::thread::hardware_concurrency());
    threads = std::max(1, distributed ? (bound ? cores : cores / ranks_on_this_host()) : cores / at_once);
  }
  ExecOptions opts{self_executable(), out, threads};
  if (!root) {
    if (!a.dry_run && !a.collect && !spec.bisect.enabled) mpi_work(spec, opts);
    return 0;
  }
  // Until rank 0 coordinates, the other ranks wait for work: any early return releases them.
  struct Release {
    int size;
    bool armed;
    ~Release() {
      if (armed) mpi_release_workers(size);
    }
  } release{mpi.size(), distributed && !a.dry_run && !a.collect && !spec.bisect.enabled};
  if (mpi.active() && !distributed && !a.quiet) std::printf("note: one MPI rank: running locally\n");
  if (distributed && a.jobs != 1) std::fprintf(stderr, "note: under mpirun each rank runs one point at a time; --jobs is ignored\n");

  const CostModel cost;
  const std::vector<PointPlan> plans = plan_sweep(spec, out, a.force, threads, cost);
  std::size_t invalid = 0;
  for (auto& p : plans) invalid += p.action == PointAction::Invalid;
  if (a.dry_run) {
    print_plan(spec, plans, out, distributed ? mpi.size() : at_once, threads, cost);
    if (spec.bisect.enabled)
      std::printf("  bisection: each point above is one bracket of %s from %g down to %g, closed at %g wide: up to %d runs "
                  "each (the first at the normal protocol, the others from the lowest angle seen flowing)\n",
                  spec.bisect.name.c_str(), spec.bisect.from, spec.bisect.to, spec.bisect.width,
                  2 + int(std::ceil(std::log2(std::max(1.0, (spec.bisect.from - spec.bisect.to) / spec.bisect.width)))));
    return invalid ? 2 : 0;
  }
  for (std::size_t i = 0; i < plans.size(); ++i)
    if (plans[i].action == PointAction::Invalid)
      std::fprintf(stderr, "error: point %s: %s\n", spec.points[i].name.c_str(), plans[i].error.c_str());
  if (invalid == plans.size()) {
    std::fprintf(stderr, "error: sweep file %s: no point has a valid scene; nothing runs\n", a.file.c_str());
    return 2;
  }
  if (a.collect) return collect_finished(spec, plans, opts, out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "error: cannot create the sweep folder '%s': %s\n", out.c_str(), ec.message().c_str());
    return 2;
  }
  const int lock = lock_folder(out);
  if (lock < 0) {
    std::fprintf(stderr, "error: another sweep is running in '%s' (it holds %s/.sweep.lock)\n", out.c_str(), out.c_str());
    return 2;
  }
  write_text_atomic(out + "/sweep.json", manifest(spec, threads).dump(2) + "\n");
  install_stop_handlers();

  if (spec.bisect.enabled) {
    if (distributed) std::fprintf(stderr, "note: a bisection runs on rank 0 only (one bracket per --jobs slot)\n");
    const int rc = run_bisection_sweep(spec, opts, at_once, a.force, a.quiet, out);
    ::close(lock);
    return rc;
  }
  std::vector<PointResult> results = initial_results(spec, plans, out);
  std::deque<std::size_t> pending;
  std::size_t reused = 0;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    if (plans[i].action == PointAction::Run || plans[i].action == PointAction::Resume) pending.push_back(i);
    reused += plans[i].action == PointAction::Skip;
  }
  if (!a.quiet)
    std::printf("sweep %s: %zu point(s): %zu to run, %zu finished before (skipped), %zu invalid; %s; %d thread(s) per run -> %s\n",
                spec.name.c_str(), plans.size(), pending.size(), reused, invalid,
                distributed ? (std::to_string(mpi.size()) + " MPI ranks").c_str() : (std::to_string(at_once) + " at once").c_str(),
                threads, out.c_str());
  std::fflush(stdout);
  std::size_t finished = 0;
  const std::size_t to_run = pending.size();
  auto done = [&](std::size_t i) {
    ++finished;
    const PointResult& r = results[i];
    const double wall = r.summary.is_object() ? r.summary.value("wall_s", 0.0) : 0.0;
    if (!a.quiet || r.status != "ok")
      std::printf("[%zu/%zu] %s: %s%s%s%s\n", finished, to_run, spec.points[i].name.c_str(), r.status.c_str(),
                  r.status == "ok" ? (" in " + hours(wall)).c_str() : "", r.where.empty() ? "" : (" (" + r.where + ")").c_str(),
                  r.error.empty() ? "" : (" - " + r.error).c_str());
    std::fflush(stdout);
  };
  if (distributed) {
    release.armed = false;
    mpi_coordinate(spec, plans, opts, results, done, mpi.size());
  } else {
    auto started = [&](std::size_t i) {
      if (!a.quiet) std::printf("start %s%s%s\n", spec.points[i].name.c_str(), plans[i].note.empty() ? "" : ": ", plans[i].note.c_str());
      std::fflush(stdout);
    };
    run_points_locally(spec, plans, opts, std::size_t(at_once), results, started, done);
  }

  const SweepTable table = build_table(spec, plans, results);
  write_text_atomic(out + "/table.csv", table.csv());
  if (const std::string cmp = compare_csv(spec, results); !cmp.empty()) write_text_atomic(out + "/compare.csv", cmp);
  std::string note;
  make_sweep_figures(spec, plans, results, out, &note);
  std::size_t ok = 0, failed = 0, interrupted = 0, not_run = 0;
  for (auto& r : results) {
    ok += r.status == "ok";
    failed += r.status == "failed";
    interrupted += r.status == "interrupted";
    not_run += r.status == "not_run";
  }
  std::printf("sweep %s: %zu ok (%zu reused), %zu failed, %zu invalid, %zu interrupted, %zu not run; table %s/table.csv\n",
              spec.name.c_str(), ok, reused, failed, invalid, interrupted, not_run, out.c_str());
  if (!note.empty() && spec.figure != SweepFigure::None) std::printf("note: %s\n", note.c_str());
  ::close(lock);
  if (stop_requested()) return 3;
  return ok == results.size() ? 0 : 1;
}


}  // namespace chute
