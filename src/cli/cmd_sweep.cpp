// `chutelab sweep SWEEP.toml`: every point of a sweep file run (locally, --jobs at a time, or
// over MPI ranks under mpirun), resumable, gathered into DIR/table.csv and the figure's data.
#include <memory>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "run/exit_codes.hpp"
#include "studies/sweep/sweep_run.hpp"

namespace chute {

void add_sweep_command(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  auto* c = app.add_subcommand("sweep", "Run every point of a sweep file (locally or under mpirun) into one folder");
  c->add_option("sweep", a->file, "Sweep file (TOML; docs/sweeps.md)")->required();
  c->add_option("--out,-o", a->out, "Sweep folder (default: sweeps/<name>-<fidelity>)");
  add_jobs(c, a->jobs, "Runs at once on this machine (ignored under mpirun: one per rank)");
  add_threads(c, a->threads, "OpenMP threads of each run (default: cores / runs at once)");
  add_deprecated_int(c, "--threads-per-run,-t", a->threads, "-j/--threads", int_range(0, 1024));
  c->add_option("--fidelity", a->fidelity, "Replace the file's fidelity by a preset: fast, paper or preview");
  c->add_flag("--dry-run,-n", a->dry_run, "Validate every point and print what would run and its cost");
  c->add_flag("--collect", a->collect, "Write the table, figure data and plots of the finished points only (also while "
                                       "the sweep runs); run nothing");
  c->add_flag("--rerun", a->force, "Rerun every point from scratch, finished ones too (their folders are overwritten)");
  add_deprecated_flag(c, "--force", a->force, "--rerun");
  c->add_flag("--quiet,-q", a->quiet, "Only failures and the final line");
  c->callback([a] {
    try {
      std::exit(run_sweep(*a));
    } catch (...) {  // a file the sweep itself could not write, ...
      std::exit(report_failure(std::current_exception()));
    }
  });
}

}  // namespace chute
