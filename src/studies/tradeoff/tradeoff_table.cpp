#include "studies/tradeoff/tradeoff_table.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "io/profile_files.hpp"
#include "measure/error_text.hpp"
#include "model/number_text.hpp"

namespace chute {

namespace fs = std::filesystem;

namespace {

// tradeoff.csv: every number in its shortest round-trip form, whole numbers as integers
// (100000, not 1e+05); "" when there is none.
std::string csv_num(double v) { return std::isfinite(v) ? integer_text(v) : ""; }
// The printed table: fixed decimals.
std::string fmt(double v, const char* f) {
  if (!std::isfinite(v)) return "";
  char b[48];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

double at(const nlohmann::json& j, const char* pointer) {
  const nlohmann::json::json_pointer p(pointer);
  if (!j.is_object() || !j.contains(p) || !j.at(p).is_number()) return NAN;
  return j.at(p).get<double>();
}

std::string text_at(const nlohmann::json& j, const char* pointer) {
  const nlohmann::json::json_pointer p(pointer);
  if (!j.is_object() || !j.contains(p)) return "";
  const auto& v = j.at(p);
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_integer()) return v.dump();
  return v.is_number() ? csv_num(v.get<double>()) : "";
}

std::string significance(const Deviation& d) {
  const int s = d.significant();
  return s < 0 ? "" : std::to_string(s);
}

}  // namespace

const std::vector<std::string>& tradeoff_main_profiles() {
  static const std::vector<std::string> n = {"phi", "vx", "T", "Zc", "chi"};
  return n;
}

std::vector<TradeoffRow> tradeoff_rows(const TradeoffPlan& plan, const std::vector<PointResult>& results,
                                       const std::string& out_dir) {
  std::vector<TradeoffRow> rows(plan.points.size());
  std::vector<std::pair<std::string, nlohmann::json>> runs;
  std::vector<std::size_t> run_row;  // run table row of each point (SIZE_MAX: none)
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i].point = &plan.points[i];
    rows[i].status = i < results.size() ? results[i].status : "not_run";
    rows[i].error = i < results.size() ? results[i].error : "";
    if (i < results.size() && results[i].summary.is_object()) rows[i].summary = results[i].summary;
    if (rows[i].status == "ok" && rows[i].summary.is_object()) {
      run_row.push_back(runs.size());
      runs.emplace_back(plan.points[i].name, rows[i].summary);
    } else {
      run_row.push_back(SIZE_MAX);
    }
  }
  if (run_row[0] == SIZE_MAX) {
    for (std::size_t i = 1; i < rows.size(); ++i) rows[i].note = "the reference run did not finish";
    return rows;
  }
  const RunTable table = build_run_table(runs);
  RunProfiles ref_prof;
  std::string ref_prof_error;
  try {
    ref_prof = read_run_profiles((fs::path(out_dir) / plan.points[0].name / "profiles.h5").string());
  } catch (const std::exception& e) {
    ref_prof_error = e.what();
  }
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (run_row[i] == SIZE_MAX) {
      rows[i].note = "no finished run";
      continue;
    }
    rows[i].averages = average_deviations(table, run_row[i], run_row[0]);
    if (!ref_prof_error.empty()) {
      rows[i].note = "profiles: " + ref_prof_error;
      continue;
    }
    try {
      const RunProfiles prof = read_run_profiles((fs::path(out_dir) / plan.points[i].name / "profiles.h5").string());
      for (const auto& name : profile_deviation_names())
        rows[i].profiles.push_back(profile_deviation(name, prof, ref_prof, ref_prof.z_bulk_lo, ref_prof.z_bulk_hi));
    } catch (const std::exception& e) {
      rows[i].note = std::string("profiles: ") + e.what();
    }
  }
  return rows;
}

SweepTable tradeoff_table(const std::vector<TradeoffRow>& rows) {
  SweepTable t;
  t.columns = {"point", "axis", "setting", "status", "k_n", "n_c", "dt", "lx", "ly", "t_relax", "t_avg", "N_total",
               "steps", "particle_steps", "threads", "wall_s", "cpu_s", "particle_steps_per_s", "particle_steps_per_cpu_s", "regime", "overlap_mean",
               "overlap_max", "overlap_rule_ok", "energy_residual"};
  for (const auto& a : deviation_averages())
    for (const char* s : {"", "_err", "_dev", "_sigma", "_significant"}) t.columns.push_back(a + s);
  for (const auto& p : profile_deviation_names())
    for (const char* s : {"_l2", "_sigma", "_significant", "_bins"}) t.columns.push_back("profile_" + p + s);
  t.columns.push_back("note");
  for (const auto& r : rows) {
    const TradeoffPoint& p = *r.point;
    const nlohmann::json& s = r.summary;
    const double n_total = at(s, "/N_flowing") + at(s, "/N_base");
    const double wall = at(s, "/wall_s"), cpu = at(s, "/cpu_s");
    // This run's own particle-steps (`steps` counts on from the initial state's step).
    const double psteps = std::round(at(s, "/particle_steps_per_s") * wall);
    std::vector<std::string> c = {p.name, p.axis.empty() ? "reference" : p.axis, p.setting, r.status,
                                  csv_num(p.k_n), csv_num(p.n_c), text_at(s, "/dt"), csv_num(p.lx), csv_num(p.ly),
                                  csv_num(p.t_relax), csv_num(p.t_avg), csv_num(n_total), text_at(s, "/steps"),
                                  csv_num(psteps), text_at(s, "/threads"), csv_num(wall), csv_num(cpu),
                                  text_at(s, "/particle_steps_per_s"), csv_num(psteps / cpu), text_at(s, "/regime"),
                                  text_at(s, "/health/overlap_mean"), text_at(s, "/health/overlap_max"),
                                  text_at(s, "/health/overlap_rule_ok"), text_at(s, "/health/energy_residual")};
    const std::vector<std::string> err_ptr = {"/averages_err/phi", "/averages_err/vx", "/averages_err/T",
                                              "/averages_err/Zc",  "/averages_err/chi", "/averages_err/zeta",
                                              "/bagnold/A_err"};
    const std::vector<std::string> val_ptr = {"/averages/phi", "/averages/vx",   "/averages/T", "/averages/Zc",
                                              "/averages/chi", "/averages/zeta", "/bagnold/A"};
    for (std::size_t k = 0; k < deviation_averages().size(); ++k) {
      c.push_back(text_at(s, val_ptr[k].c_str()));
      c.push_back(text_at(s, err_ptr[k].c_str()));
      if (k < r.averages.size()) {
        c.push_back(csv_num(r.averages[k].dev));
        c.push_back(csv_num(r.averages[k].sigma));
        c.push_back(significance(r.averages[k]));
      } else {
        c.insert(c.end(), 3, "");
      }
    }
    for (std::size_t k = 0; k < profile_deviation_names().size(); ++k) {
      if (k < r.profiles.size()) {
        c.push_back(csv_num(r.profiles[k].dev));
        c.push_back(csv_num(r.profiles[k].sigma));
        c.push_back(significance(r.profiles[k]));
        c.push_back(std::to_string(r.profiles[k].bins));
      } else {
        c.insert(c.end(), 4, "");
      }
    }
    c.push_back(r.error.empty() ? r.note : r.error);
    t.rows.push_back(std::move(c));
  }
  return t;
}

std::string tradeoff_text(const std::vector<TradeoffRow>& rows) {
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> head = {"point", "status", "wall s", "cpu s", "Mstep/s", "ovl mean", "ovl max"};
  for (const auto& a : deviation_averages()) head.push_back(a == "bagnold_A" ? "A %" : a + " %");
  for (const auto& p : tradeoff_main_profiles()) head.push_back("L2 " + p + " %");
  cells.push_back(head);
  // A deviation to the precision its noise supports (two digits of σ), two decimals when σ is
  // unknown.
  auto pct = [](const Deviation& d) {
    if (!std::isfinite(d.dev)) return std::string("-");
    const int s = d.significant();
    const std::string v = std::isfinite(d.sigma) && d.sigma > 0 ? number_to_error(100 * d.dev, 100 * d.sigma)
                                                                 : fmt(100 * d.dev, "%.2f");
    return (v[0] == '-' ? v : "+" + v) + (s > 0 ? "*" : s < 0 ? "?" : "");
  };
  for (const auto& r : rows) {
    const nlohmann::json& s = r.summary;
    std::vector<std::string> c = {r.point->name, r.status, fmt(at(s, "/wall_s"), "%.1f"), fmt(at(s, "/cpu_s"), "%.1f"),
                                  fmt(at(s, "/particle_steps_per_s") * 1e-6, "%.2f"),
                                  fmt(100 * at(s, "/health/overlap_mean"), "%.3f%%"),
                                  fmt(100 * at(s, "/health/overlap_max"), "%.2f%%")};
    for (std::size_t k = 0; k < deviation_averages().size(); ++k)
      c.push_back(k < r.averages.size() ? pct(r.averages[k]) : (r.point->axis.empty() ? "ref" : "-"));
    for (const auto& name : tradeoff_main_profiles()) {
      std::string v = r.point->axis.empty() ? "ref" : "-";
      for (const auto& d : r.profiles)
        if (d.observable == name) v = pct(d);
      c.push_back(v);
    }
    cells.push_back(std::move(c));
  }
  std::vector<std::size_t> w(head.size(), 0);
  for (const auto& row : cells)
    for (std::size_t k = 0; k < row.size(); ++k) w[k] = std::max(w[k], row[k].empty() ? 1 : row[k].size());
  std::ostringstream o;
  for (const auto& row : cells) {
    for (std::size_t k = 0; k < row.size(); ++k) {
      const std::string v = row[k].empty() ? "-" : row[k];
      o << (k ? "  " : "") << v;
      if (k + 1 < row.size()) o << std::string(w[k] - v.size(), ' ');
    }
    o << "\n";
  }
  o << "deviations from the reference in %: depth averages (x - x_ref)/|x_ref|, profiles relative L2 over the bulk;\n"
       "* = more than 2 sigma (noise of both runs combined), ? = sigma unknown; overlaps mean/max in % of d\n";
  return o.str();
}

}  // namespace chute
