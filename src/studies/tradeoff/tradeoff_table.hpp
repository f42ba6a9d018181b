#pragma once
// The results of a speed–accuracy study: per fidelity its cost (wall time, particle-steps/s),
// its health (overlaps, energy residual) and the deviation of every depth average and profile
// from the reference run with the noise σ of that deviation (src/measure/deviation.hpp), as
// tradeoff.csv and as the printed table.
#include <string>
#include <vector>

#include "studies/sweep/sweep_exec.hpp"
#include "studies/sweep/sweep_table.hpp"
#include "studies/tradeoff/tradeoff_plan.hpp"
#include "measure/deviation.hpp"

namespace chute {

struct TradeoffRow {
  const TradeoffPoint* point = nullptr;
  std::string status, error;
  nlohmann::json summary;          // null when the run left none
  std::vector<Deviation> averages;  // against the reference (empty for it, or when either is missing)
  std::vector<Deviation> profiles;
  std::string note;                // why deviations are missing
};

// results[i] belongs to plan.points[i]; run folders are out_dir/<point name>.
std::vector<TradeoffRow> tradeoff_rows(const TradeoffPlan& plan, const std::vector<PointResult>& results,
                                       const std::string& out_dir);

// One row per fidelity (columns: docs/accuracy.md).
SweepTable tradeoff_table(const std::vector<TradeoffRow>& rows);
// Aligned text: cost, overlaps and the relative deviations in percent ('*' significant, > 2σ;
// '?' σ unknown).
std::string tradeoff_text(const std::vector<TradeoffRow>& rows);

// The profiles shown in the printed table and the plot (the csv has every one).
const std::vector<std::string>& tradeoff_main_profiles();

}  // namespace chute
