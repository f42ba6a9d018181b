#include "studies/sweep/sweep_table.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "model/number_text.hpp"
#include "studies/sweep/sweep_names.hpp"

// The compare table comes with the profile module (src/measure/run_table); without it a sweep
// writes its own table only.
#if __has_include("measure/run_table.hpp")
#include "measure/run_table.hpp"
#define CHUTELAB_SWEEP_COMPARE 1
#endif

namespace chute {

namespace {

// Kinetic energy per flowing grain (mgd) below which a run without a regime verdict counts as
// arrested: the threshold of the stage judge in run/observers.cpp.
constexpr double kArrestedKineticEnergy = 1e-5;

// Summary keys the parameter columns already show, or that say nothing about the result.
const std::set<std::string> kSkipped = {
    "version", "scene", "seed", "N_flowing", "H_nominal", "theta_deg", "mu", "k_n", "k_t", "e_n", "dt",
    "damping", "t_contact", "z_base", "base_source", "base_build_s", "steps", "neighbor_builds",
    "memory_bytes_per_grain", "interrupted", "error", "box", "stages", "threads", "wall_s",
    "cpu_s", "particle_steps_per_s", "wall_s_this_process", "cpu_s_this_process"};
// The results the paper's figures read, first; the cost of the run, last.
const std::vector<std::string> kFirst = {"regime", "averages", "bagnold"};
const std::vector<std::string> kLast = {"threads", "wall_s", "cpu_s", "particle_steps_per_s"};

std::string json_cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();  // numbers: shortest text that reads back to the same double
}

std::string num(double v) { return number_text(v); }  // shortest round-trip

// Scalars of v under prefix, nested objects flattened with dots; lists are left out.
void flatten(const nlohmann::json& v, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out) {
  if (v.is_object()) {
    for (auto& [k, x] : v.items()) flatten(x, prefix.empty() ? k : prefix + "." + k, out);
  } else if (!v.is_array()) {
    out.emplace_back(prefix, json_cell(v));
  }
}

// A summary's result cells in column order: kFirst objects, other scalars, other objects, kLast.
std::vector<std::pair<std::string, std::string>> result_cells(const nlohmann::json& sum) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!sum.is_object()) return out;
  for (auto& k : kFirst)
    if (sum.contains(k)) flatten(sum[k], k, out);
  for (auto& [k, v] : sum.items())
    if (!kSkipped.count(k) && !v.is_structured() &&
        std::find(kFirst.begin(), kFirst.end(), k) == kFirst.end())
      out.emplace_back(k, json_cell(v));
  for (auto& [k, v] : sum.items())
    if (!kSkipped.count(k) && v.is_object() && std::find(kFirst.begin(), kFirst.end(), k) == kFirst.end())
      flatten(v, k, out);
  for (auto& k : kLast)
    if (sum.contains(k)) out.emplace_back(k, json_cell(sum[k]));
  return out;
}

std::string varied_value(const SweepPoint& p, const std::string& key) {
  for (auto& [k, v] : p.varied)
    if (k == key) return plain_value(v);
  return "";
}

}  // namespace

std::string SweepTable::csv() const {
  std::ostringstream o;
  for (std::size_t c = 0; c < columns.size(); ++c) o << (c ? "," : "") << csv_cell(columns[c]);
  o << "\n";
  for (auto& r : rows) {
    for (std::size_t c = 0; c < columns.size(); ++c) o << (c ? "," : "") << csv_cell(c < r.size() ? r[c] : "");
    o << "\n";
  }
  return o.str();
}

int SweepTable::column(const std::string& name) const {
  auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : int(it - columns.begin());
}

std::string SweepTable::cell(std::size_t row, const std::string& name) const {
  const int c = column(name);
  return c < 0 || row >= rows.size() || std::size_t(c) >= rows[row].size() ? "" : rows[row][std::size_t(c)];
}

std::optional<double> summary_at(const nlohmann::json& summary, const std::vector<std::string>& path) {
  const nlohmann::json* v = &summary;
  for (auto& p : path) {
    if (!v->is_object() || !v->contains(p)) return std::nullopt;
    v = &(*v)[p];
  }
  if (v->is_object())
    for (const char* k : {"value", "mean"})
      if (v->contains(k) && (*v)[k].is_number()) return (*v)[k].get<double>();
  if (v->is_number()) return v->get<double>();
  return std::nullopt;
}

std::string flow_state(const nlohmann::json& sum) {
  if (!sum.is_object()) return "";
  // Adaptive runs: decided by what ended the relaxation (the trend test, or arrest for good).
  if (const std::string st = settled_state(sum); !st.empty())
    return st == "arrested" ? "arrested" : st == "relaxed" || st == "flowing" || st == "steady_measured" ? "flowing" : "undecided";
  std::string verdict;
  if (sum.contains("regime")) {
    const auto& r = sum["regime"];
    if (r.is_string()) verdict = r.get<std::string>();
    else if (r.is_object())
      for (const char* k : {"class", "regime", "label", "name", "state"})
        if (r.contains(k) && r[k].is_string()) {
          verdict = r[k].get<std::string>();
          break;
        }
  }
  if (verdict == "arrested") return "arrested";
  if (verdict == "steady" || verdict == "accelerating") return "flowing";
  if (!verdict.empty()) return "undecided";  // "transient": neither steady nor stopped yet
  if (sum.contains("stages"))
    for (auto& st : sum["stages"])
      if (st.value("ended_by", "") == "arrested") return "arrested";
  const auto ke = summary_at(sum, {"final_kinetic_energy"});
  const auto n = summary_at(sum, {"N_flowing"});
  if (ke && n && *n > 0) return *ke / *n < kArrestedKineticEnergy ? "arrested" : "flowing";
  return "";
}

SweepTable build_table(const SweepSpec& s, const std::vector<PointPlan>& plans, const std::vector<PointResult>& results) {
  SweepTable t;
  t.columns = {"point", "status", "error", "fidelity"};
  std::vector<std::string> varied;
  for (auto& a : s.axes)
    for (auto& k : a.keys) varied.push_back(k);
  t.columns.insert(t.columns.end(), varied.begin(), varied.end());
  const std::vector<std::string> params = {"H", "theta_deg", "mu", "k_n", "e_n", "n_c", "dt", "lx", "ly",
                                           "seed", "t_protocol", "t_measure", "N_flowing", "flow"};
  t.columns.insert(t.columns.end(), params.begin(), params.end());
  // Chains and adaptive stopping add where a point started from and whether it settled.
  bool chained = false, adaptive = false;
  for (auto& p : s.points) chained = chained || p.parent >= 0;
  for (auto& r : results) adaptive = adaptive || !settled_state(r.summary).empty();
  if (chained) t.columns.push_back("starts_from");
  if (adaptive) t.columns.push_back("settled");
  const std::size_t fixed_cols = t.columns.size();

  // Result columns: the union over the runs, in the order they first appear.
  std::vector<std::vector<std::pair<std::string, std::string>>> cells(results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    cells[i] = result_cells(results[i].summary);
    for (auto& [k, v] : cells[i])
      if (t.column(k) < 0) t.columns.push_back(k);
  }
  // Keep the run's cost at the end whatever order the runs showed it in.
  std::stable_partition(t.columns.begin() + std::ptrdiff_t(fixed_cols), t.columns.end(), [](const std::string& c) {
    return std::find(kLast.begin(), kLast.end(), c) == kLast.end();
  });

  const std::string fidelity = s.fidelity_text();
  for (std::size_t i = 0; i < results.size(); ++i) {
    std::vector<std::string> row(t.columns.size());
    auto put = [&](const std::string& col, const std::string& v) { row[std::size_t(t.column(col))] = v; };
    put("point", s.points[i].name);
    put("status", results[i].status);
    put("error", results[i].error);
    put("fidelity", fidelity);
    for (auto& k : varied) put(k, varied_value(s.points[i], k));
    if (plans[i].action != PointAction::Invalid) {
      const PointParams& p = plans[i].params;
      const std::vector<std::pair<std::string, double>> pv = {
          {"H", p.h},   {"theta_deg", p.theta_deg}, {"mu", p.mu}, {"k_n", p.k_n}, {"e_n", p.e_n},
          {"n_c", p.n_c}, {"dt", p.dt}, {"lx", p.lx}, {"ly", p.ly}, {"seed", double(p.seed)},
          {"t_protocol", p.t_total}, {"t_measure", p.t_measure}, {"N_flowing", double(p.n_flowing)}};
      for (auto& [k, v] : pv) put(k, num(v));
    }
    if (results[i].status == "ok") put("flow", flow_state(results[i].summary));
    if (chained && s.points[i].parent >= 0) put("starts_from", s.points[std::size_t(s.points[i].parent)].name);
    if (adaptive && results[i].status == "ok") put("settled", settled_state(results[i].summary));
    for (auto& [k, v] : cells[i]) put(k, v);
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string compare_csv(const SweepSpec& s, const std::vector<PointResult>& results) {
#ifdef CHUTELAB_SWEEP_COMPARE
  std::vector<std::pair<std::string, nlohmann::json>> runs;
  for (std::size_t i = 0; i < results.size(); ++i)
    if (results[i].summary.is_object()) runs.emplace_back(s.points[i].name, results[i].summary);
  return runs.empty() ? std::string() : run_table_csv(build_run_table(runs));
#else
  (void)s, (void)results;
  return "";
#endif
}

SweepTable theta_stop_table(const SweepSpec& s, const std::vector<PointPlan>& plans, const std::vector<PointResult>& results) {
  SweepTable t;
  t.columns = {"H", "theta_arrested_max", "theta_flowing_min", "theta_stop", "runs", "fidelity"};
  std::map<double, std::vector<std::pair<double, bool>>> by_h;  // H → (θ, flows)
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].status != "ok") continue;
    const std::string f = flow_state(results[i].summary);
    if (f != "arrested" && f != "flowing") continue;
    by_h[plans[i].params.h].emplace_back(plans[i].params.theta_deg, f == "flowing");
  }
  for (auto& [h, runs] : by_h) {
    std::sort(runs.begin(), runs.end());
    double flow_min = NAN, arrest_max = NAN;
    for (auto& [th, flows] : runs)
      if (flows && std::isnan(flow_min)) flow_min = th;
    for (auto& [th, flows] : runs)
      if (!flows && (std::isnan(flow_min) || th < flow_min)) arrest_max = th;
    const bool bracket = !std::isnan(flow_min) && !std::isnan(arrest_max);
    t.rows.push_back({num(h), std::isnan(arrest_max) ? "" : num(arrest_max), std::isnan(flow_min) ? "" : num(flow_min),
                      bracket ? num(0.5 * (arrest_max + flow_min)) : "", std::to_string(runs.size()), s.fidelity_text()});
  }
  return t;
}

SweepTable zeta_table(const SweepSpec& s, const std::vector<PointPlan>& plans, const std::vector<PointResult>& results) {
  (void)plans;
  SweepTable t;
  const std::string series = s.plot.series.empty() ? "series" : s.plot.series;
  const std::string x = s.plot.x.empty() ? "x" : s.plot.x;
  t.columns = {series, x, "chi", "Zc", "zeta", "zeta_over_max", "flow", "fidelity"};
  std::map<std::string, double> max_zeta;
  std::vector<std::optional<double>> zeta(results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].status != "ok") continue;
    const auto& sum = results[i].summary;
    zeta[i] = summary_at(sum, {"averages", "zeta"});
    const auto chi = summary_at(sum, {"averages", "chi"}), zc = summary_at(sum, {"averages", "Zc"});
    if (!zeta[i] && chi && zc) zeta[i] = *chi * *zc;
    if (zeta[i]) {
      const std::string g = varied_value(s.points[i], s.plot.series);
      max_zeta[g] = std::max(max_zeta.count(g) ? max_zeta[g] : -INFINITY, *zeta[i]);
    }
  }
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].status != "ok") continue;
    const auto& sum = results[i].summary;
    const std::string g = varied_value(s.points[i], s.plot.series);
    auto cell = [](const std::optional<double>& v) { return v ? num(*v) : std::string(); };
    const bool norm = zeta[i] && max_zeta.count(g) && max_zeta[g] > 0;
    t.rows.push_back({g, varied_value(s.points[i], s.plot.x), cell(summary_at(sum, {"averages", "chi"})),
                      cell(summary_at(sum, {"averages", "Zc"})), cell(zeta[i]),
                      norm ? num(*zeta[i] / max_zeta[g]) : "", flow_state(sum), s.fidelity_text()});
  }
  return t;
}

}  // namespace chute
