// chutelab: the command line. Subcommands live in their drivers' files (see commands.hpp).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "app/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ChuteLab: DEM simulations of dense granular flows down a bumpy incline"};
  app.set_version_flag("--version", std::string("chutelab ") + CHUTELAB_VERSION);
  app.require_subcommand(1);
  chute::add_run_commands(app);
  chute::add_keys_command(app);
  chute::add_compare_command(app);
  chute::add_render_commands(app);
  chute::add_plot_command(app);
  chute::add_convert_command(app);
  chute::add_bench_commands(app);
  chute::add_live_command(app);
  chute::add_sweep_command(app);
  chute::add_tradeoff_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return 0;
}
