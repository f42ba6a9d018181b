#include "measure/run_table.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "measure/error_text.hpp"
#include "model/number_text.hpp"

namespace chute {

namespace fs = std::filesystem;

const std::vector<RunColumn>& run_columns() {
  static const std::vector<RunColumn> c = {
      {"run", "", true},
      {"scene", "/scene", false},
      {"regime", "/regime", true},
      {"theta_deg", "/theta_deg", true},
      {"mu", "/mu", true},
      {"k_n", "/k_n", true},
      {"e_n", "/e_n", false},
      {"H_nominal", "/H_nominal", true},
      {"N_flowing", "/N_flowing", false},
      {"seed", "/seed", false},
      {"dt", "/dt", false},
      {"time", "/time", false},
      {"t_start", "/averaging_window/t_start", false},
      {"t_end", "/averaging_window/t_end", false},
      {"samples", "/averaging_window/samples", false},
      {"phi", "/averages/phi", true},
      {"phi_err", "/averages_err/phi", false},
      {"vx", "/averages/vx", true},
      {"vx_err", "/averages_err/vx", false},
      {"T", "/averages/T", true},
      {"T_err", "/averages_err/T", false},
      {"Zc", "/averages/Zc", true},
      {"Zc_err", "/averages_err/Zc", false},
      {"chi", "/averages/chi", true},
      {"chi_err", "/averages_err/chi", false},
      {"zeta", "/averages/zeta", true},
      {"zeta_err", "/averages_err/zeta", false},
      {"bagnold_A", "/bagnold/A", true},
      {"bagnold_A_err", "/bagnold/A_err", false},
      {"bagnold_r2", "/bagnold/r2", false},
      {"H_measured", "/H_measured", true},
      {"T_max_z", "/T_max_z", false},
      {"diss_sliding", "/dissipation/sliding", false},
      {"diss_normal", "/dissipation/normal", false},
      {"diss_tangential", "/dissipation/tangential", false},
      {"gravity_power", "/dissipation/gravity_power", false},
      {"residual_rel", "/dissipation/residual_rel", false},
      {"mu_eff", "/rheology/mu_eff", false},
      {"mu_eff_err", "/rheology/mu_eff_err", false},
      {"I_bulk", "/rheology/I_bulk", false},
      {"wall_s", "/wall_s", false},
  };
  return c;
}

int RunTable::column(const std::string& name) const {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return static_cast<int>(k);
  return -1;
}


RunTable build_run_table(const std::vector<std::pair<std::string, nlohmann::json>>& runs) {
  RunTable t;
  for (const auto& c : run_columns()) t.columns.push_back(c.name);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [label, js] : runs) {
    std::vector<std::string> cells;
    std::vector<double> vals;
    for (const auto& c : run_columns()) {
      if (!*c.pointer) {
        cells.push_back(label);
        vals.push_back(nan);
        continue;
      }
      const nlohmann::json::json_pointer p(c.pointer);
      if (!js.contains(p) || js.at(p).is_null()) {
        cells.emplace_back();
        vals.push_back(nan);
      } else if (js.at(p).is_number()) {
        const double v = js.at(p).get<double>();
        cells.push_back(number_text(v));  // shortest round-trip: the CSV's exact value
        vals.push_back(v);
      } else if (js.at(p).is_string()) {
        cells.push_back(js.at(p).get<std::string>());
        vals.push_back(nan);
      } else {
        cells.push_back(js.at(p).dump());
        vals.push_back(nan);
      }
    }
    t.cells.push_back(std::move(cells));
    t.values.push_back(std::move(vals));
  }
  return t;
}

RunTable build_run_table(const std::vector<std::string>& dirs) {
  std::vector<std::pair<std::string, nlohmann::json>> runs;
  std::set<std::string> names;
  bool repeated = false;
  for (const auto& d : dirs) {
    const std::string name = fs::path(d).lexically_normal().filename().string();
    repeated = repeated || !names.insert(name).second;
  }
  for (const auto& d : dirs) {
    const fs::path file = fs::path(d) / "summary.json";
    if (!fs::exists(file))
      throw RunTableError("'" + d + "' has no summary.json (not a run folder, or its run did not finish)");
    std::ifstream f(file);
    nlohmann::json js;
    try {
      js = nlohmann::json::parse(f);
    } catch (const std::exception& e) {
      throw RunTableError("'" + file.string() + "' is not valid JSON: " + e.what());
    }
    if (!js.is_object()) throw RunTableError("'" + file.string() + "' is not a JSON object");
    const std::string label = repeated ? d : fs::path(d).lexically_normal().filename().string();
    runs.emplace_back(label, std::move(js));
  }
  return build_run_table(runs);
}

std::string run_table_csv(const RunTable& t) {
  auto field = [](const std::string& x) {
    if (x.find_first_of(",\"\n") == std::string::npos) return x;
    std::string q = "\"";
    for (char c : x) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::ostringstream o;
  for (std::size_t c = 0; c < t.columns.size(); ++c) o << (c ? "," : "") << field(t.columns[c]);
  o << "\n";
  for (const auto& row : t.cells) {
    for (std::size_t c = 0; c < row.size(); ++c) o << (c ? "," : "") << field(row[c]);
    o << "\n";
  }
  return o.str();
}

std::string run_table_text(const RunTable& t, bool all) {
  std::vector<std::size_t> shown;
  for (std::size_t c = 0; c < t.columns.size(); ++c)
    if (all || run_columns()[c].brief) shown.push_back(c);
  // On the terminal a measured value (one with an X_err column) to the precision its error
  // supports, the error to two digits, anything else to six; the CSV keeps every digit.
  std::vector<int> err_col(t.columns.size(), -1);
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    const std::string& n = t.columns[c];
    err_col[c] = n.size() > 4 && n.compare(n.size() - 4, 4, "_err") == 0 ? static_cast<int>(c) : t.column(n + "_err");
  }
  std::vector<std::vector<std::string>> cells = t.cells;
  for (std::size_t r = 0; r < cells.size(); ++r)
    for (std::size_t c = 0; c < cells[r].size(); ++c)
      if (std::isfinite(t.values[r][c]))
        cells[r][c] = number_to_error(t.values[r][c], err_col[c] < 0 ? NAN : t.values[r][err_col[c]]);
  std::vector<std::size_t> width(t.columns.size(), 0);
  for (auto c : shown) {
    width[c] = t.columns[c].size();
    for (const auto& row : cells) width[c] = std::max(width[c], row[c].empty() ? 1 : row[c].size());
  }
  std::ostringstream o;
  auto line = [&](auto get) {
    for (std::size_t k = 0; k < shown.size(); ++k) {
      std::string s = get(shown[k]);
      if (s.empty()) s = "-";
      o << (k ? "  " : "") << s;
      if (k + 1 < shown.size()) o << std::string(width[shown[k]] - s.size(), ' ');
    }
    o << "\n";
  };
  line([&](std::size_t c) { return t.columns[c]; });
  for (const auto& row : cells) line([&](std::size_t c) { return row[c]; });
  return o.str();
}

}  // namespace chute
