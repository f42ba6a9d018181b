#pragma once
#include "test_paths.hpp"
// Shared by the sweep tests: a temporary folder, the tiny chute and its fidelity, file helpers.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <string>
#include <vector>

#include "tiny_chute.hpp"

namespace chute::sweep_test {

namespace fs = std::filesystem;

using Tmp = testing::TestFolder;

// The tiny chute of the run tests at θ = 28°: 108 flowing grains, 3 time units in all.
inline const std::string kTinyScene = testing::tiny_poured_chute("[flow]\ntheta_deg = 28.0\n");

// Its fidelity: what the presets would make of it, at test size.
inline const char* kTinyFidelity = R"([fidelity]
preset = "preview"
k_n = 5.6e3
n_c = 20
lx = 6.0
ly = 6.0
erase_duration = 1.0
relax_duration = 1.0
measure_duration = 1.0
)";

inline void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

inline std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline int sh(const std::string& cmd, std::string* out = nullptr) {
  const std::string log = (fs::temp_directory_path() / ("chutelab-sweep-out-" + std::to_string(::getpid()))).string();
  const int rc = std::system((cmd + " > " + log + " 2>&1").c_str());
  if (out) *out = read(log);
  fs::remove(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

inline std::string chutelab() { return test_paths::binary; }

// A CSV file (table.csv, tradeoff.csv) as rows of column -> cell; quoted cells may hold commas
// and doubled quotes.
inline std::vector<std::map<std::string, std::string>> read_csv_rows(const fs::path& p) {
  const auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::string cur;
    bool q = false;
    for (std::size_t i = 0; i < l.size(); ++i) {
      const char c = l[i];
      if (q && c == '"' && i + 1 < l.size() && l[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        q = !q;
      } else if (c == ',' && !q) {
        cells.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    cells.push_back(cur);
    return cells;
  };
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  const auto head = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(f, line)) {
    const auto cells = split(line);
    std::map<std::string, std::string> r;
    for (std::size_t i = 0; i < head.size() && i < cells.size(); ++i) r[head[i]] = cells[i];
    rows.push_back(r);
  }
  return rows;
}

// A row without the run's cost (wall and CPU time differ from one run to the next).
inline std::map<std::string, std::string> without_cost(std::map<std::string, std::string> row) {
  for (const char* k : {"wall_s", "cpu_s", "particle_steps_per_s"}) row.erase(k);
  return row;
}

}  // namespace chute::sweep_test
