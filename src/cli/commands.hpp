#pragma once
// Each driver adds its subcommand(s) to the CLI11 app; main.cpp only lists them.
#include <CLI/CLI.hpp>
#include <string>

namespace chute {

void add_run_commands(CLI::App& app);   // run, check
void add_demo_commands(CLI::App& app);  // demo, demo-probe
void add_keys_command(CLI::App& app);   // keys
void add_compare_command(CLI::App& app);  // compare
void add_render_commands(CLI::App& app);  // render, bench-render
void add_plot_command(CLI::App& app);     // plot
void add_convert_command(CLI::App& app);  // convert (cmd_convert.cpp)
void add_bench_commands(CLI::App& app);   // bench, bench-worker (cmd_bench.cpp)
void add_live_command(CLI::App& app);   // live
void add_serve_command(CLI::App& app);  // serve (the classroom's web page)
void add_sweep_command(CLI::App& app);  // sweep
void add_tradeoff_command(CLI::App& app);  // tradeoff (cmd_tradeoff.cpp)
void add_reproduce_command(CLI::App& app);  // reproduce (cmd_reproduce.cpp)

}  // namespace chute
