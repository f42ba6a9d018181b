#pragma once
// The combined table of a sweep (table.csv): one row per point, in sweep order, with its
// status, the fidelity, the varied values, the scene's parameters and what the run's
// summary.json holds (regime, averages, bagnold and any other results, flattened as
// "averages.phi"; a key a run lacks is an empty cell). Also the derived tables of the figures:
// θ_stop(H) for the phase diagram and ζ/ζ_max against μ.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "measure/settled_state.hpp"
#include "studies/sweep/sweep_exec.hpp"
#include "studies/sweep/sweep_plan.hpp"
#include "studies/sweep/sweep_spec.hpp"

namespace chute {

struct SweepTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  std::string csv() const;
  int column(const std::string& name) const;  // -1 when absent
  std::string cell(std::size_t row, const std::string& name) const;  // "" when absent
};

SweepTable build_table(const SweepSpec& s, const std::vector<PointPlan>& plans,
                       const std::vector<PointResult>& results);

// "arrested" or "flowing" from a run's summary: the regime classifier's verdict where the
// summary has one ("steady" and "accelerating" flow; "transient" is "undecided"), else a stage
// that ended because the flow arrested, else the final kinetic energy per flowing grain.
// "" without a summary.
std::string flow_state(const nlohmann::json& summary);
// settled_state(summary): measure/settled_state.hpp.

// A number in the summary at a path ({"averages", "zeta"}); an object there gives its "value"
// or "mean". Empty when absent.
std::optional<double> summary_at(const nlohmann::json& summary, const std::vector<std::string>& path);

// Per flow height: the largest arrested angle below the smallest flowing one and their
// midpoint θ_stop (columns H, theta_arrested_max, theta_flowing_min, theta_stop, runs, fidelity).
SweepTable theta_stop_table(const SweepSpec& s, const std::vector<PointPlan>& plans,
                            const std::vector<PointResult>& results);

// The `chutelab compare` table (src/measure/run_table) of the runs that have a summary, each
// labelled by its point: the same columns as `chutelab compare DIR/*/`. "" in a build without it.
std::string compare_csv(const SweepSpec& s, const std::vector<PointResult>& results);

// ζ = ⟨χ⟩⟨Z_c⟩ per point and ζ/ζ_max within each series (plot.series; plot.x on the x axis).
SweepTable zeta_table(const SweepSpec& s, const std::vector<PointPlan>& plans,
                      const std::vector<PointResult>& results);

}  // namespace chute
