#include "measure/settled_state.hpp"

namespace chute {

std::string settled_state(const nlohmann::json& sum) {
  if (!sum.is_object() || !sum.contains("stopping") || !sum["stopping"].contains("relax")) return "";
  const auto& relax = sum["stopping"]["relax"];
  const std::string until = relax.value("until", "");
  if (until != "relaxed" && until != "decided") return "";
  const std::string how = relax.value("ended_by", "");
  const std::string measure = sum["stopping"].contains("measure") ? sum["stopping"]["measure"].value("ended_by", "") : "";
  if (how == "arrested" || measure == "arrested") return "arrested";
  if (how == "relaxed") return "relaxed";
  if (how == "flowing") return "flowing";  // decided: a sustained flow
  if (until == "decided") return "undecided";  // the longest duration was reached
  // The longest relaxation was reached, but the measuring window (>= 800 τ in the adaptive
  // protocol) itself passes the trend test: a steady flow was measured, its noise having hidden
  // the trend over the relaxation's short window.
  if (sum.contains("trend_measured") && sum["trend_measured"].value("steady", false)) return "steady_measured";
  return "not_relaxed";
}

}  // namespace chute
