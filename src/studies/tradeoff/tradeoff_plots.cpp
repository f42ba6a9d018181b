#include "studies/tradeoff/tradeoff_plots.hpp"

// render/ is a separate library (VTK); without it the study still writes its table.
#if __has_include("charts.hpp")
#define CHUTELAB_TRADEOFF_PLOTS 1
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "charts.hpp"
#include "style.hpp"
#endif

namespace chute {

#ifdef CHUTELAB_TRADEOFF_PLOTS
namespace {

constexpr double kFloorPercent = 1e-3;  // deviations below this are drawn at it (log scale)

// log10 |dev| in % against log10(CPU seconds), one series per observable; each point is one
// fidelity.
Panel pareto_panel(const std::vector<TradeoffRow>& rows, bool profiles, const std::vector<std::string>& names) {
  Panel p;
  p.x_title = "log10 cost (CPU seconds of the run)";
  // Both axes logarithmic: deviations span 0.01 % to several 100 %.
  p.y_title = profiles ? "log10 profile L2 distance from reference (%)" : "log10 |deviation| of depth average (%)";
  p.legend = true;
  for (std::size_t k = 0; k < names.size(); ++k) {
    Curve c;
    c.label = names[k] == "bagnold_A" ? "A" : names[k];
    c.colour = curve_colour(k);
    c.line = false;
    c.points = true;
    for (const auto& r : rows) {
      const std::vector<Deviation>& ds = profiles ? r.profiles : r.averages;
      for (const auto& d : ds) {
        if (d.observable != names[k] || !std::isfinite(d.dev)) continue;
        // CPU time: on a shared machine the wall time says more about the load than the run.
        const double cost = r.summary.contains("cpu_s") ? r.summary.value("cpu_s", NAN)
                                                        : r.summary.value("wall_s", NAN) * r.summary.value("threads", 1.0);
        if (!(cost > 0)) continue;
        c.x.push_back(std::log10(cost));
        c.y.push_back(std::log10(std::max(100 * std::abs(d.dev), kFloorPercent)));
      }
    }
    if (!c.x.empty()) p.curves.push_back(std::move(c));
  }
  if (p.curves.empty()) p.empty_note = " (no deviation measured)";
  return p;
}

}  // namespace
#endif

std::vector<std::string> draw_tradeoff_plots(const std::vector<TradeoffRow>& rows, const std::string& title,
                                             const std::string& out_dir, std::string* note) {
  std::vector<std::string> written;
#ifdef CHUTELAB_TRADEOFF_PLOTS
  namespace fs = std::filesystem;
  Figure f;
  f.title = title + "\nrelative deviation from the reference against cost; one point per fidelity";
  f.columns = 2;
  f.panels = {pareto_panel(rows, false, deviation_averages()), pareto_panel(rows, true, tradeoff_main_profiles())};
  f.width = 1800;
  f.height = 900;
  try {
    fs::create_directories(fs::path(out_dir) / "plots");
    write_figure(f, (fs::path(out_dir) / "plots" / "pareto.png").string());
    written.push_back("plots/pareto.png");
  } catch (const std::exception& e) {
    if (note) *note = std::string("pareto.png: ") + e.what();
  }
#else
  (void)rows, (void)title, (void)out_dir;
  if (note) *note = "plot not drawn: this build has no render/ library; tradeoff.csv holds its data";
#endif
  return written;
}

}  // namespace chute
