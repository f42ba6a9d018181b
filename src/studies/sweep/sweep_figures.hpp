#pragma once
// What a sweep's figure is made from: figure.json (the runs to overlay, their legend labels,
// the x and series parameters, the fidelity line every figure carries), the figure's derived
// tables (theta_stop.csv, zeta.csv), and the plots themselves once render/ draws them.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/sweep/sweep_table.hpp"

namespace chute {

// The description of the figure (written as figure.json).
nlohmann::json figure_description(const SweepSpec& s, const std::vector<PointResult>& results);

// Writes figure.json, the derived tables and the plots into out_dir. Returns the files written
// (relative to out_dir) and, in *note, what could not be drawn and why.
std::vector<std::string> make_sweep_figures(const SweepSpec& s, const std::vector<PointPlan>& plans,
                                            const std::vector<PointResult>& results, const std::string& out_dir,
                                            std::string* note);

}  // namespace chute
