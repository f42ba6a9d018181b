#include "studies/sweep/sweep_figures.hpp"

#include <fstream>

#include "studies/sweep/sweep_plots.hpp"
#include "io/run_folder.hpp"

namespace chute {

namespace {

// Legend text of a point: its axes' names and labels ("theta 24", "kn k0/100"); a point that
// is not one of the axes' combinations (a bisection's run) is named by its folder.
std::string legend(const SweepSpec& s, std::size_t point) {
  const auto& idx = s.points[point].axis_index;
  if (s.bisect.enabled || idx.size() != s.axes.size()) return s.points[point].name;
  std::string out;
  for (std::size_t a = 0; a < s.axes.size(); ++a) {
    if (!out.empty()) out += ", ";
    out += (s.axes[a].name.empty() ? s.axes[a].keys.front() : s.axes[a].name) + " " + s.axes[a].labels[idx[a]];
  }
  return out.empty() ? s.points[point].name : out;
}

bool selected(const SweepSpec& s, std::size_t point) {
  for (auto& [key, value] : s.plot.select) {
    bool match = false;
    for (auto& [k, v] : s.points[point].varied) match = match || (k == key && plain_value(v) == value);
    if (!match) return false;
  }
  return true;
}

}  // namespace

nlohmann::json figure_description(const SweepSpec& s, const std::vector<PointResult>& results) {
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    nlohmann::json varied = nlohmann::json::object();
    for (auto& [k, v] : s.points[i].varied) varied[k] = plain_value(v);
    runs.push_back({{"point", s.points[i].name},
                    {"dir", s.points[i].name},
                    {"label", legend(s, i)},
                    {"status", results[i].status},
                    {"in_profile_overlay", selected(s, i)},
                    {"varied", varied}});
  }
  nlohmann::json sel = nlohmann::json::object();
  for (auto& [k, v] : s.plot.select) sel[k] = v;
  return {{"sweep", s.name},
          {"description", s.description},
          {"figure", to_string(s.figure)},
          {"fidelity", s.fidelity_text()},
          {"title", (s.description.empty() ? s.name : s.description) + " [fidelity " + s.fidelity_text() + "]"},
          {"x", s.plot.x},
          {"series", s.plot.series},
          {"select", sel},
          {"table", "table.csv"},
          {"runs", runs}};
}

std::vector<std::string> make_sweep_figures(const SweepSpec& s, const std::vector<PointPlan>& plans,
                                            const std::vector<PointResult>& results, const std::string& out_dir,
                                            std::string* note) {
  std::vector<std::string> written;
  nlohmann::json fig = figure_description(s, results);
  // A bisection's fit of θ_stop(H) (sweep_bisect.cpp writes it first): the plot draws it.
  if (s.figure == SweepFigure::PhaseDiagram && s.bisect.enabled) {
    std::ifstream f(out_dir + "/theta_stop_fit.json");
    if (f) try {
        fig["theta_stop_fit"] = nlohmann::json::parse(f);
      } catch (const std::exception&) {
      }
  }
  write_text_atomic(out_dir + "/figure.json", fig.dump(2) + "\n");
  written.push_back("figure.json");
  SweepTable theta_stop, zeta;
  if (s.figure == SweepFigure::PhaseDiagram) {
    theta_stop = theta_stop_table(s, plans, results);
    write_text_atomic(out_dir + "/theta_stop.csv", theta_stop.csv());
    written.push_back("theta_stop.csv");
  }
  if (s.figure == SweepFigure::MuEffect) {
    zeta = zeta_table(s, plans, results);
    write_text_atomic(out_dir + "/zeta.csv", zeta.csv());
    written.push_back("zeta.csv");
  }
  if (s.figure == SweepFigure::None) return written;

  // ---- RENDER HOOK: the one call site of the sweep's plots (sweep_plots.cpp, render/) ----
  std::vector<std::string> notes;
  for (auto& f : draw_sweep_plots(s, fig, theta_stop, zeta, out_dir, &notes)) written.push_back(f);
  if (note) {
    note->clear();
    for (auto& n : notes) *note += (note->empty() ? "" : "; ") + n;
  }
  return written;
}

}  // namespace chute
