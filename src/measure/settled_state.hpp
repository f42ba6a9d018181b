#pragma once
// How an adaptive run settled, from its summary.json: one rule for the sweep tables (column
// `settled`), the figures (hollow markers) and the reproduction's verdicts.
#include <string>

#include <nlohmann/json.hpp>

namespace chute {

// Adaptive runs (relax stage until = "relaxed" or "decided"): "relaxed", "flowing" (decided: a
// sustained flow), "arrested", "not_relaxed" or "undecided" (the longest duration was reached),
// "steady_measured" (the longest relaxation was reached, but the trend test passes over the
// whole measuring window: summary "trend_measured"); "" for other runs.
std::string settled_state(const nlohmann::json& summary);

// An adaptive run that never became steady ("not_relaxed"): drawn hollow, left out of verdicts.
inline bool never_steady(const nlohmann::json& summary) { return settled_state(summary) == "not_relaxed"; }

}  // namespace chute
