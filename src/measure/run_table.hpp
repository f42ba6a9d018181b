#pragma once
// A table of runs: each run folder's parameters and results read from its summary.json.
// Used by `chutelab compare`, and meant for sweeps and the speed–accuracy study.
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace chute {

struct RunTableError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RunTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> cells;  // per run, formatted ("" = not in that run)
  std::vector<std::vector<double>> values;      // per run, numeric (NaN if missing or text)
  int column(const std::string& name) const;    // -1 if absent
};

// The columns, in order, with the summary.json entry each one reads ("/averages/phi", ...).
struct RunColumn {
  const char* name;
  const char* pointer;
  bool brief;  // shown in the terminal table
};
const std::vector<RunColumn>& run_columns();

// One row per run folder (throws RunTableError naming the folder when its summary.json is
// missing or unreadable). label: the folder's name, or its path if names repeat.
RunTable build_run_table(const std::vector<std::string>& run_dirs);
RunTable build_run_table(const std::vector<std::pair<std::string, nlohmann::json>>& runs);

std::string run_table_csv(const RunTable& t);
// Aligned text: the brief columns (all of them when all = true).
std::string run_table_text(const RunTable& t, bool all = false);

}  // namespace chute
