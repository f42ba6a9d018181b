#pragma once
// The sweep's plots, drawn with render/ (multi-run profile overlays, depth averages against the
// varied parameter, the phase diagram, ζ/ζ_max against μ) into <sweep>/plots/. A build without
// render/ draws nothing and says so.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/sweep/sweep_table.hpp"

namespace chute {

bool sweep_plots_available();

// fig: figure_description(); theta_stop / zeta: the figure's derived tables (may be empty).
// Returns the files written (relative to out_dir); what could not be drawn goes to notes.
std::vector<std::string> draw_sweep_plots(const SweepSpec& s, const nlohmann::json& fig,
                                          const SweepTable& theta_stop, const SweepTable& zeta,
                                          const std::string& out_dir, std::vector<std::string>* notes);

}  // namespace chute
