#pragma once
// A number for JSON output: the value when finite, null otherwise (JSON has no NaN or infinity).
#include <cmath>

#include <nlohmann/json.hpp>

namespace chute::json_out {

inline nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

}  // namespace chute::json_out
