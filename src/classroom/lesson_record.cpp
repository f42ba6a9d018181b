#include "classroom/lesson_record.hpp"
#include "measure/json_number.hpp"

#include <cmath>

namespace chute {

namespace {
using json_out::num;  // (measure/json_number.hpp)
bool same(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(a)); }
}  // namespace

LessonRecord::LessonRecord(const LayerEstimator& est, ParadoxOptions opt, std::size_t max_points)
    : est_(est), opt_(opt), max_points_(std::max<std::size_t>(16, max_points)) {}

void LessonRecord::change(double t, double mu, double theta_deg, double e_n) {
  visit_ = Visit{};
  visit_.mu = mu;
  visit_.theta = theta_deg;
  visit_.e_n = e_n;
  visit_.t_change = t;
  visit_.window = std::make_unique<LayerWindow>(est_, opt_.blocks, opt_.block_frames);
  have_visit_ = true;
}

void LessonRecord::event(double t, const std::string& what, const std::string& source) {
  events_.push_back({t, what, source});
}

void LessonRecord::thin() {
  // Every other point of the older half goes: the whole lesson stays on the chart, recent
  // frames at full resolution.
  const std::size_t half = series_.size() / 2;
  std::vector<LayerAverages> kept;
  kept.reserve(series_.size());
  for (std::size_t i = 0; i < series_.size(); ++i)
    if (i >= half || i % 2 == 0) kept.push_back(series_[i]);
  series_.swap(kept);
}

void LessonRecord::frame(const Snapshot& s, const LayerAverages& now, double ke) {
  series_.push_back(now);
  if (series_.size() > max_points_) thin();
  if (!have_visit_) change(s.time, s.model.mu, s.theta_deg, s.model.e_n);
  Visit& v = visit_;
  if (!v.steady) {
    v.t.push_back(s.time);
    v.ke.push_back(ke);
    v.vx.push_back(now.vx);
    const RegimeVerdict r = classify_regime(v.t, v.ke, v.vx, v.t_change, s.time, opt_.regime);
    char b[200];
    // The judge looks at its window or, when there is less, at all there is: a visit must
    // first last one whole window before it can count as steady.
    const bool long_enough = s.time - v.t_change >= opt_.regime.window;
    if (r.regime == Regime::Steady && long_enough) {
      v.steady = true;
      v.t_steady = s.time;
      std::snprintf(b, sizeof b, "steady since t = %.0f: averaging", s.time);
    } else {
      std::snprintf(b, sizeof b, "settling since t = %.0f (%s; judged over %.0f time units at least)", v.t_change,
                    long_enough ? to_string(r.regime) : "too short yet", opt_.regime.window);
    }
    status_ = b;
    if (!v.steady) return;
  }
  v.window->add(s);
  keep_point(v);
}

void LessonRecord::keep_point(const Visit& v) {
  const LayerWindow::Result r = v.window->result();
  for (Point& p : points_)
    if (same(p.mu, v.mu) && same(p.theta, v.theta) && same(p.e_n, v.e_n)) {
      // A visit to a point seen before replaces it once it has averaged longer.
      if (r.samples >= p.r.samples || p.r.t_end >= v.t_steady) p.r = r;
      return;
    }
  points_.push_back({v.mu, v.theta, v.e_n, r});
}

nlohmann::json LessonRecord::series_json() const {
  nlohmann::json t = nlohmann::json::array(), vx = t, T = t, Zc = t, chi = t;
  for (const auto& a : series_) {
    t.push_back(a.t);
    vx.push_back(num(a.vx));
    T.push_back(num(a.T));
    Zc.push_back(num(a.Zc));
    chi.push_back(num(a.chi));
  }
  return {{"t", t}, {"vx", vx}, {"T", T}, {"Zc", Zc}, {"chi", chi}};
}

nlohmann::json LessonRecord::events_json() const {
  nlohmann::json e = nlohmann::json::array();
  for (const auto& ev : events_) e.push_back({{"t", ev.t}, {"what", ev.what}, {"source", ev.source}});
  return e;
}

nlohmann::json LessonRecord::paradox_json() const {
  nlohmann::json pts = nlohmann::json::array();
  for (const Point& p : points_) {
    const bool current = have_visit_ && same(p.mu, visit_.mu) && same(p.theta, visit_.theta) && same(p.e_n, visit_.e_n);
    pts.push_back({{"mu", p.mu}, {"theta_deg", p.theta}, {"e_n", p.e_n}, {"current", current},
                   {"vx", num(p.r.value.vx)}, {"vx_err", num(p.r.error.vx)},
                   {"T", num(p.r.value.T)}, {"T_err", num(p.r.error.T)},
                   {"Zc", num(p.r.value.Zc)}, {"Zc_err", num(p.r.error.Zc)},
                   {"chi", num(p.r.value.chi)}, {"chi_err", num(p.r.error.chi)},
                   {"t_start", p.r.t_start}, {"t_end", p.r.t_end}, {"frames", p.r.samples}, {"blocks", p.r.blocks}});
  }
  return {{"status", status_}, {"points", pts}};
}

}  // namespace chute
