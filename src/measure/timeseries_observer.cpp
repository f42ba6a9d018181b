#include "measure/timeseries_observer.hpp"
#include "measure/json_number.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>


namespace chute {

namespace {
nlohmann::json trend_json(const TrendVerdict& v) {
  return {{"trend", to_string(v.trend)}, {"drift", v.drift}, {"drift_bound", v.drift_bound},
          {"blocks", v.blocks}, {"window", v.window}};
}
}  // namespace

nlohmann::json verdict_json(const RegimeVerdict& v) {
  using json_out::num;
  return {{"regime", to_string(v.regime)}, {"reason", v.reason},     {"t_from", num(v.t_from)},
          {"t_to", num(v.t_to)},           {"window", num(v.window)}, {"drift_vx", num(v.drift_vx)},
          {"drift_ke", num(v.drift_ke)},   {"vx_mean", num(v.vx_mean)}, {"ke_mean", num(v.ke_mean)},
          {"steady_onset", num(v.steady_onset)}, {"samples", v.samples}};
}

void TimeSeriesObserver::stage_begin(const Snapshot& s) {
  const bool same = resumed_ && series_.size() && series_.stage_names[series_.stage.back()] == s.stage;
  resumed_ = false;
  if (!same) {
    prev_stage_start_ = stage_start_;
    stage_start_ = s.time;
  }
}

RegimeVerdict TimeSeriesObserver::final_verdict() const {
  const auto& s = series_;
  double a = NAN, b = NAN;
  for (std::size_t r = 0; r < s.size(); ++r)
    if (s.measuring[r]) {
      if (!std::isfinite(a)) a = s.t[r];
      b = s.t[r];
    }
  if (!std::isfinite(a)) {
    a = stage_start_;
    b = s.size() ? s.t.back() : stage_start_;
  }
  return classify_regime(s.t, s.ke, s.vx_mean, a, b, opt_.regime);
}

RegimeVerdict TimeSeriesObserver::stage_verdict(double now) const {
  return classify_regime(series_.t, series_.ke, series_.vx_mean, stage_start_, now, opt_.regime);
}

bool TimeSeriesObserver::arrested_now(double now) const {
  return stage_verdict(now).regime == Regime::Arrested;
}

bool TimeSeriesObserver::steady_now(double now) const {
  if (now - stage_start_ < opt_.regime.window) return false;
  return stage_verdict(now).regime == Regime::Steady;
}

// V_x at the tolerance, KE at twice it (KE ∝ V²), inside the current stage; neither divided by
// a mean below its scale of arrest.
TrendVerdict TimeSeriesObserver::trend_of(double now, bool kinetic_energy, TrendParams p) const {
  if (kinetic_energy) p.tol *= 2.0;
  const double v_floor = std::sqrt(2.0 * opt_.regime.ke_arrest);
  return trend_test_growing(series_.t, kinetic_energy ? series_.ke : series_.vx_mean, stage_start_, now, p,
                            kinetic_energy ? opt_.regime.ke_arrest : v_floor);
}

TrendVerdict TimeSeriesObserver::trend_now(double now, bool kinetic_energy) const {
  return trend_of(now, kinetic_energy, opt_.trend);
}

// The trend test over the whole last stage (the measuring window of the adaptive protocol): V_x
// at the relaxation's tolerance, KE at twice it. A relaxation that reached its longest duration
// without passing (noise hid the trend over its short window) still measured a steady flow when
// the 800 τ or more measured show no trend: settled_state.cpp calls that `steady_measured`.
nlohmann::json TimeSeriesObserver::trend_over_last_stage(double now) const {
  TrendParams p = opt_.trend;
  p.window = now - stage_start_;
  p.max_window = 0;  // that window only
  p.block = std::max(p.block, opt_.measured_block);
  const TrendVerdict vx = trend_of(now, false, p), ke = trend_of(now, true, p);
  return {{"steady", vx.trend == Trend::Steady && ke.trend == Trend::Steady}, {"vx", trend_json(vx)}, {"ke", trend_json(ke)}};
}

bool TimeSeriesObserver::relaxed_now(double now) const {
  if (now - stage_start_ < opt_.trend.window) return false;
  return trend_now(now, false).trend == Trend::Steady && trend_now(now, true).trend == Trend::Steady;
}

bool TimeSeriesObserver::arrested_for_good_now(double now) const {
  ArrestParams p;
  p.ke_arrest = opt_.regime.ke_arrest;
  p.arrest_time = opt_.regime.arrest_time;
  p.decay_window = opt_.arrest_decay_window;
  return now - stage_start_ >= std::max(p.arrest_time, p.decay_window) &&
         arrested_for_good(series_.t, series_.ke, now, p);
}

bool TimeSeriesObserver::sustained_now(double now) const {
  FlowParams p = opt_.flow;
  p.min_time = std::max(p.min_time, p.trend.window);  // the window lies inside the stage
  return flow_sustained(series_.t, series_.ke, stage_start_, now, p);
}

namespace {
// Relaxation and measurement time used, the longest allowed and what ended them: the stage
// before the last and the last stage of the protocol (erase, relax, measure).
nlohmann::json stopping_json(const nlohmann::json& stages, double relax_start, double measure_start, double end) {
  nlohmann::json j = nlohmann::json::object();
  if (!stages.is_array() || stages.size() < 2) return j;
  auto part = [&](const nlohmann::json& st, double used) {
    return nlohmann::json{{"stage", st.value("name", "")}, {"time", used}, {"max", st.value("duration", 0.0)},
                          {"until", st.value("until", "")}, {"ended_by", st.value("ended_by", "")}};
  };
  j["relax"] = part(stages[stages.size() - 2], measure_start - relax_start);
  j["measure"] = part(stages[stages.size() - 1], end - measure_start);
  return j;
}
}  // namespace

void TimeSeriesObserver::finish(const Snapshot& snap, nlohmann::json& summary) {
  const RegimeVerdict v = final_verdict();
  summary["regime"] = to_string(v.regime);
  summary["regime_detail"] = verdict_json(v);
  if (summary.contains("stages"))
    summary["stopping"] = stopping_json(summary["stages"], prev_stage_start_, stage_start_, snap.time);
  if (series_.size() > 0) {
    const TrendVerdict tv = trend_now(snap.time, false);
    summary["trend_vx"] = trend_json(tv);
    summary["trend_vx"]["reason"] = tv.reason;
    if (snap.time > stage_start_) summary["trend_measured"] = trend_over_last_stage(snap.time);
  }
}

std::vector<double> encode_strings(const std::vector<std::string>& s) {
  std::vector<double> v;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (k) v.push_back('\n');
    for (unsigned char c : s[k]) v.push_back(c);
  }
  return v;
}

std::vector<std::string> decode_strings(const std::vector<double>& v) {
  std::vector<std::string> out(1);
  for (double c : v) {
    if (c == '\n') out.emplace_back();
    else out.back() += static_cast<char>(static_cast<unsigned char>(c));
  }
  if (v.empty()) out.clear();
  return out;
}

void TimeSeriesObserver::save(Archive& a) const {
  const auto& s = series_;
  a.put("t", s.t);
  a.put("theta", s.theta);
  a.put("ke", s.ke);
  a.put("ke_rot", s.ke_rot);
  a.put("vx_mean", s.vx_mean);
  a.put("z_com", s.z_com);
  a.put("zc", s.zc);
  a.put("chi", s.chi);
  a.put("e_elastic", s.e_elastic);
  a.put("w_gravity", s.w_gravity);
  a.put("e_dissipated", s.e_dissipated);
  a.put("stage", std::vector<double>(s.stage.begin(), s.stage.end()));
  a.put("measuring", std::vector<double>(s.measuring.begin(), s.measuring.end()));
  a.put("stage_names", encode_strings(s.stage_names));
  a.put("stage_start", {stage_start_, prev_stage_start_});
}

void TimeSeriesObserver::load(const Archive& a) {
  TimeSeries s;
  s.t = a.get("t");
  const std::size_t n = s.t.size();
  auto col = [&](const char* name) {
    auto v = a.get(name);
    if (v.size() != n)
      throw std::runtime_error(std::string("time series checkpoint: column ") + name + " has " +
                               std::to_string(v.size()) + " rows, expected " + std::to_string(n));
    return v;
  };
  s.theta = col("theta");
  s.ke = col("ke");
  s.ke_rot = col("ke_rot");
  s.vx_mean = col("vx_mean");
  s.z_com = col("z_com");
  s.zc = col("zc");
  s.chi = col("chi");
  s.e_elastic = col("e_elastic");
  s.w_gravity = col("w_gravity");
  s.e_dissipated = col("e_dissipated");
  for (double x : col("stage")) s.stage.push_back(static_cast<std::int32_t>(x));
  for (double x : col("measuring")) s.measuring.push_back(x != 0 ? 1 : 0);
  s.stage_names = decode_strings(a.get("stage_names"));
  for (auto k : s.stage)
    if (k < 0 || k >= static_cast<std::int32_t>(s.stage_names.size()))
      throw std::runtime_error("time series checkpoint: stage index out of range");
  const auto st = a.get("stage_start");
  // One value in checkpoints written before the summary's "stopping" block existed.
  if (st.size() != 1 && st.size() != 2) throw std::runtime_error("time series checkpoint: bad stage_start");
  stage_start_ = st[0];
  prev_stage_start_ = st.size() == 2 ? st[1] : st[0];
  series_ = std::move(s);
  resumed_ = true;
}

}  // namespace chute
