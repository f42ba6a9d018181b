#pragma once
// The Pareto plot of a speed–accuracy study (plots/pareto.png): per observable, its deviation
// from the reference against the run's cost, drawn with render/ charts. A build without render/
// draws nothing and says so.
#include <string>
#include <vector>

#include "studies/tradeoff/tradeoff_table.hpp"

namespace chute {

// Returns the files written (relative to out_dir); what could not be drawn goes to *note.
std::vector<std::string> draw_tradeoff_plots(const std::vector<TradeoffRow>& rows, const std::string& title,
                                             const std::string& out_dir, std::string* note);

}  // namespace chute
