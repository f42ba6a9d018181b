// chutelab: the command line. Subcommands live in their drivers' files (see commands.hpp).
#include <malloc.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "run/install_paths.hpp"

namespace {
// The classroom commands run on shared or busy machines, where OpenMP threads that spin while
// waiting make a two-thread run many times slower. libgomp reads OMP_WAIT_POLICY once, when it
// is loaded, so when it is unset the process starts itself again with it set to passive.
void passive_omp_wait_for_classroom_commands(int argc, char** argv) {
  if (argc < 2 || std::getenv("OMP_WAIT_POLICY")) return;
  if (std::strcmp(argv[1], "demo") != 0 && std::strcmp(argv[1], "live") != 0 &&
      std::strcmp(argv[1], "serve") != 0) return;
  ::setenv("OMP_WAIT_POLICY", "passive", 0);
  ::execv("/proc/self/exe", argv);  // returns only on failure: then go on as we are
}
}  // namespace

int main(int argc, char** argv) {
  // A portable installation hands over to its AVX-512 build here when the CPU has AVX-512.
  if (const int rc = chute::start_kernel_build(argv)) return rc;
  passive_omp_wait_for_classroom_commands(argc, argv);
  // Arrays of 256 KiB and more (grains, pair lists, history) in their own mappings, returned
  // to the system when freed: glibc's default raises this threshold after the first such free,
  // and the heap then keeps every outgrown copy of a growing pair list resident.
  ::mallopt(M_MMAP_THRESHOLD, 256 * 1024);
  CLI::App app{"ChuteLab: DEM simulations of dense granular flows down a bumpy incline"};
  app.set_version_flag("--version", [] {  // (what runs, and where its shipped scenes are)
    return std::string("chutelab ") + CHUTELAB_VERSION + " (kernels built for " + chute::kernel_build() +
           "; scenes in " + chute::scenes_dir() + ")";
  });
  app.require_subcommand(1);
  chute::add_run_commands(app);
  chute::add_keys_command(app);
  chute::add_compare_command(app);
  chute::add_render_commands(app);
  chute::add_plot_command(app);
  chute::add_convert_command(app);
  chute::add_bench_commands(app);
  chute::add_live_command(app);
  chute::add_serve_command(app);
  chute::add_demo_commands(app);
  chute::add_sweep_command(app);
  chute::add_tradeoff_command(app);
  chute::add_reproduce_command(app);
  chute::add_help_command(app);
  chute::add_man_command(app);
  const int rc = chute::parse_command_line(app, argc, argv);
  return rc < 0 ? 0 : rc;
}
