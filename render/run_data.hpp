#pragma once
// What the plots read from a run folder: profiles.csv, timeseries.csv (by column name; extra
// columns are ignored, missing ones leave their panel empty) and summary.json. Missing files
// are noted, not fatal: a plot shows what there is.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace chute {

struct Columns {
  std::vector<std::string> names;                          // in file order
  std::map<std::string, std::vector<double>> numbers;      // numeric columns
  std::map<std::string, std::vector<std::string>> texts;   // the others (e.g. stage)
  std::size_t rows = 0;
  const std::vector<double>* get(const std::string& name) const;  // nullptr if absent
};

// Through VTK's delimited-text reader (header row, comma separated). RenderError if the file
// is missing or unreadable.
Columns read_csv(const std::string& path);

struct RunData {
  std::string dir, name;           // name: the folder's last component
  nlohmann::json summary;          // {} if summary.json is missing
  std::optional<Columns> profiles, timeseries;
  std::vector<std::string> notes;  // what was missing or unreadable
};
RunData load_run(const std::string& dir);

// summary value at a dotted path ("bagnold.A"); NaN if absent or not a number.
double summary_number(const nlohmann::json& summary, const std::string& path);

}  // namespace chute
