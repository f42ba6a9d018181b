#pragma once
// The paper's figures from run folders: a run's profiles (φ, V_x with the Bagnold fit, T, Z_c,
// χ against z) and time series (kinetic energy and mean velocity, averaging window shaded);
// for sweeps, overlays with one curve per run and depth-averaged values against a parameter
// (the paper's insets). Sweep drivers call these directly; `chutelab plot` wraps them.
#include <string>
#include <vector>

#include "charts.hpp"
#include "run_data.hpp"

namespace chute {

// Axis title of a profile column or summary key in the paper's units ("vx" -> "V_x / √(gd)").
std::string quantity_title(const std::string& name);

Figure profiles_figure(const RunData& run);    // RenderError if the run has no profiles.csv
Figure timeseries_figure(const RunData& run);  // RenderError if the run has no timeseries.csv

struct OverlayOptions {
  std::vector<std::string> columns{"phi", "vx", "T", "Zc", "chi"};
  bool z_over_h = false;  // abscissa z/H (the paper's collapse) instead of z/d
};
// One curve per run (label[k] in the legend; empty labels = folder names).
Figure profile_overlay_figure(const std::vector<RunData>& runs, const std::vector<std::string>& labels,
                              const OverlayOptions& o = {});

// Depth average: mean of a profile column over the bins with lo·H ≤ z ≤ hi·H, H = the run's
// H_measured (else H_nominal). NaN when nothing qualifies.
struct DepthRange {
  double lo = 0.0, hi = 1.0;
};
double depth_average(const RunData& run, const std::string& column, const DepthRange& r = {});
// A run's value of a quantity: a profile column (depth-averaged), "zeta" (⟨χ⟩⟨Z_c⟩) or
// "summary.<path>" (e.g. summary.bagnold.A).
double run_quantity(const RunData& run, const std::string& quantity, const DepthRange& r = {});

// One panel per quantity, against the summary value `parameter` (e.g. "mu", "theta_deg").
Figure parameter_figure(const std::vector<RunData>& runs, const std::string& parameter,
                        const std::vector<std::string>& quantities, const DepthRange& r = {});

// OUT_DIR/profiles.png and OUT_DIR/timeseries.png of the run folder dir, as far as its files
// allow (a run writes its own into dir/plots). Returns the files written; what could not be
// drawn is appended to notes.
std::vector<std::string> plot_run(const std::string& dir, const std::string& out_dir,
                                  std::vector<std::string>* notes = nullptr);

}  // namespace chute
