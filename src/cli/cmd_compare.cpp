// Subcommand compare: a table of runs' parameters and averages (terminal and CSV).
#include <cstdio>
#include <memory>

#include "cli/commands.hpp"
#include "run/exit_codes.hpp"
#include "io/run_folder.hpp"
#include "measure/run_table.hpp"

namespace chute {

void add_compare_command(CLI::App& app) {
  struct Args {
    std::vector<std::string> dirs;
    std::string csv;
    bool all = false, force = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmp = app.add_subcommand("compare", "Table of run folders' parameters and depth averages");
  cmp->add_option("runs", a->dirs, "Run folders (each with a summary.json)")->required();
  cmp->add_option("--csv", a->csv, "Also write the full table (every column) as CSV to this file");
  cmp->add_flag("--all", a->all, "Print every column, not only the main ones");
  cmp->add_flag("--force", a->force, "Overwrite the --csv file if it exists");
  cmp->callback([a] {
    try {
      if (!a->csv.empty()) check_output_file(a->csv, a->force, {".csv"});
      const RunTable t = build_run_table(a->dirs);
      std::fputs(run_table_text(t, a->all).c_str(), stdout);
      if (!a->csv.empty()) write_text_atomic(a->csv, run_table_csv(t));
    } catch (...) {
      std::exit(report_failure(std::current_exception()));
    }
    std::exit(0);
  });
}

}  // namespace chute
