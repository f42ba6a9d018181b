// Subcommands bench and bench-worker: the benchmark of docs/performance.md (src/bench/).
#include <memory>

#include "bench/bench_run.hpp"
#include "bench/bench_worker.hpp"
#include "cli/commands.hpp"
#include "cli/options.hpp"

namespace chute {

void add_bench_commands(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  auto* b = app.add_subcommand("bench", "Benchmark ChuteLab against LAMMPS and LIGGGHTS (writes bench.json)");
  b->add_flag("--quick", a->quick, "One short repeat of each run: a smoke check, its figures are not for comparison");
  b->add_option("--out,-o", a->out, "Result file (default bench.json)");
  auto* codes = b->add_option("--codes", a->codes,
                              "Codes to run (chutelab lammps liggghts; default all, a missing peer skipped; a peer "
                              "named here and missing: exit 2 with the package to install)")
                    ->delimiter(',');
  b->add_option("--workloads", a->workloads, "Workloads (lammps_chute paper_h20_k0_100 paper_h20_k0)")->delimiter(',');
  b->add_option("--threads,-j", a->threads, "Thread / process counts (default 1,2)")->delimiter(',')->check(int_range(1, 1024));
  b->add_option("--repeats", a->repeats, "Repeats of every run (default 5, 1 with --quick)")->check(int_range(1, 100));
  b->add_option("--min-seconds", a->min_seconds, "Shortest timed run, seconds of step loop (default 10; not with --quick)")->check(num_range(0.0, 1e4));
  b->add_option("--steps-scale", a->steps_scale, "Multiply the timed steps of every run")->check(num_range(0.01, 100.0));
  b->add_option("--peer-skin", a->peer_skin, "Neighbour skin of LAMMPS/LIGGGHTS (default: ChuteLab's)")->check(num_range(0.0, 2.0));
  b->add_option("--cache-dir", a->cache_dir, "Where the workload states are cached (default ~/.cache/chutelab/bench)");
  b->add_option("--work-dir", a->work_dir, "Where run logs go (default /tmp/chutelab-bench)");
  b->add_option("--timeout", a->timeout_s, "Longest single run, seconds")->check(num_range(1.0, 1e5));
  auto no_install = std::make_shared<bool>(false);
  add_deprecated_flag(b, "--no-install", *no_install, "the default (bench never installs packages)");
  b->add_option("--omp-wait-policy", a->omp_wait_policy, "OMP_WAIT_POLICY of ChuteLab's runs (passive, active, or \"\" for the default)");
  b->add_option("--mpi-args", a->mpi_args, "Extra mpirun arguments for the peers' multi-process runs");
  b->add_option("--ke-check-steps", a->ke_check_steps, "Steps over which kinetic energies are compared")->check(int_range(1, 1LL << 40));
  b->add_flag("!--no-observers", a->observers, "Skip measuring the default observers' and the VTU/PNG output cost");
  b->add_option("--output-frames", a->output_frames, "VTU / PNG frames over an output-cost run")->check(int_range(1, 1000));
  b->callback([a, codes, no_install] {
    a->codes_given = codes->count() > 0;
    std::exit(run_bench(*a));
  });

  auto w = std::make_shared<WorkerArgs>();
  auto* wk = app.add_subcommand("bench-worker", "Internal: ChuteLab's timed side of the benchmark");
  wk->group("");  // hidden
  wk->add_option("scene", w->scene)->required()->check(CLI::ExistingFile);
  wk->add_option("--steps", w->steps)->check(int_range(1, 1LL << 40));
  wk->add_option("--ke-every", w->ke_every)->check(int_range(1, 1LL << 40));
  wk->add_option("--threads", w->threads)->check(int_range(1, 1024));
  wk->add_option("--json", w->json)->required();
  wk->add_flag("--observers", w->observers);
  wk->add_option("--vtu-frames", w->vtu_frames)->check(int_range(0, 100000));
  wk->add_option("--png-frames", w->png_frames)->check(int_range(0, 100000));
  wk->callback([w] { std::exit(bench_worker(*w)); });
}

}  // namespace chute
