#include "studies/sweep/sweep_bisect.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/run_folder.hpp"
#include "studies/sweep/sweep_fidelity.hpp"
#include "studies/sweep/sweep_table.hpp"
#include "studies/sweep/theta_stop_fit.hpp"

namespace chute {

namespace fs = std::filesystem;

namespace {

std::string angle_text(double a) {  // shortest text that reads back: 22.125, 30
  std::ostringstream o;
  o.precision(10);
  o << a;
  return o.str();
}

}  // namespace

Outcome outcome_of(const std::string& flow) {
  if (flow == "flowing") return Outcome::Flowing;
  if (flow == "arrested") return Outcome::Arrested;
  return Outcome::Undecided;
}

std::optional<double> Bisection::next() const {
  if (!status_.empty()) return std::nullopt;
  if (!hi_seen_) return hi_;
  if (hi_ - lo_ > width_ + 1e-9) return 0.5 * (lo_ + hi_);
  if (!lo_seen_) return lo_;
  return std::nullopt;
}

void Bisection::record(double angle, Outcome o) {
  ++runs_;
  if (o == Outcome::Undecided) {
    status_ = "undecided at " + angle_text(angle);
    return;
  }
  if (!hi_seen_) {  // the first run, at the steepest angle
    if (o == Outcome::Arrested) {
      status_ = "above the range";
      lo_ = angle;
      lo_seen_ = true;
      return;
    }
    hi_seen_ = true;
  } else if (o == Outcome::Flowing) {
    hi_ = angle;
    if (angle <= lo_ + 1e-9) status_ = "below the range";
  } else {
    lo_ = angle;
    lo_seen_ = true;
  }
  if (status_.empty() && closed()) status_ = "bracketed";
}

namespace {

// One bracket being run: its [[vary]] point, the runs made for it (angle → run index).
struct Unit {
  std::size_t point;
  long running = -1;
  bool stopped = false;  // replay only: its next run has not finished
  std::map<double, std::size_t> run_of;
};

std::string run_name(const SweepSpec& s, const BisectSpec& b, const Unit& u, double angle) {
  return s.points[u.point].name + "_" + b.name + angle_text(angle);
}

bool is_finished(const SweepSpec& s, const BisectSpec& b, const Unit& u, double angle, const std::string& out_dir) {
  return summary_complete((fs::path(out_dir) / run_name(s, b, u, angle)).string());
}

// Adds the run of `u` at `angle` to r.runs (a point of its own), warm-started from `from`.
std::size_t add_run(const SweepSpec& s, const BisectSpec& b, BisectRun& r, const Unit& u, double angle,
                    const std::optional<double>& from, const std::string& out_dir) {
  const SweepPoint& base = s.points[u.point];
  SweepPoint pt;
  pt.name = run_name(s, b, u, angle);
  pt.varied = base.varied;
  pt.axis_index = base.axis_index;
  for (const auto& kv : base.sets)
    if (kv.rfind("name=", 0) != 0) pt.sets.push_back(kv);
  for (const auto& k : b.keys) {
    pt.sets.push_back(k + "=" + angle_text(angle) + (angle_text(angle).find('.') == std::string::npos ? ".0" : ""));
    pt.varied.emplace_back(k, angle_text(angle));
  }
  if (from) {
    const std::string parent = base.name + "_" + b.name + angle_text(*from);
    for (auto& kv : fidelity_field_overrides("erase_duration", 0.0, s.stage_names)) pt.sets.push_back(kv);
    pt.sets.push_back("initial_state=\"" +
                      (fs::absolute(out_dir) / parent / "final_state.h5").lexically_normal().string() + "\"");
    for (std::size_t i = 0; i < r.runs.points.size(); ++i)
      if (r.runs.points[i].name == parent) pt.parent = long(i);
  }
  pt.sets.push_back("name=\"" + s.name + "-" + pt.name + "\"");
  r.runs.points.push_back(std::move(pt));
  r.runs.chains.push_back({r.runs.points.size() - 1});
  r.plans.push_back(plan_point(r.runs, r.runs.points.size() - 1, out_dir, false, 1, CostModel{}));
  r.results.emplace_back();
  return r.runs.points.size() - 1;
}

}  // namespace

BisectRun run_bisections(const SweepSpec& s, const ExecOptions& o, std::size_t jobs, bool force,
                         const std::function<void(const std::string&)>& say, bool replay_only) {
  const BisectSpec& b = s.bisect;
  BisectRun r;
  r.runs = s;
  r.runs.points.clear();
  r.runs.chains.clear();
  std::vector<Unit> units;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    r.brackets.emplace_back(b.from, b.to, b.width);
    Unit u;
    u.point = i;
    units.push_back(std::move(u));
  }
  ProcessPool pool(r.runs, o, jobs);
  std::map<std::size_t, std::size_t> unit_of;  // run index → unit
  std::map<std::size_t, double> angle_of;      // run index → its angle
  auto finish = [&](std::size_t run, const PointResult& res) {
    r.results[run] = res;
    Unit& u = units[unit_of[run]];
    u.running = -1;
    const double angle = angle_of[run];
    const Outcome out = res.status == "ok" ? outcome_of(flow_state(res.summary)) : Outcome::Undecided;
    r.brackets[u.point].record(angle, out);
    say(r.runs.points[run].name + ": " + (res.status == "ok" ? flow_state(res.summary) : res.status + " " + res.error) +
        " -> bracket [" + angle_text(r.brackets[u.point].lo()) + ", " + angle_text(r.brackets[u.point].hi()) + "]" +
        (r.brackets[u.point].status().empty() ? "" : " " + r.brackets[u.point].status()));
  };
  for (;;) {
    bool any = false;
    for (auto& [run, res] : pool.reap()) {
      finish(run, res);
      any = true;
    }
    // Gives unit u its next run. True when that run was finished by an earlier invocation and
    // only read back: u is then asked again, so that on a resumed sweep it starts its first
    // unfinished run before the units after it (the costliest first, as the sweep file orders
    // them). False when it started a run, or has none to start now.
    auto next_run = [&](Unit& u) {
      if (stop_requested() || u.running >= 0 || u.stopped || !pool.has_room()) return false;
      const auto angle = r.brackets[u.point].next();
      if (!angle) return false;
      if (replay_only && !is_finished(s, b, u, *angle, o.out_dir)) {
        u.stopped = true;
        return false;
      }
      const std::size_t run = add_run(s, b, r, u, *angle, r.brackets[u.point].warm_start(), o.out_dir);
      unit_of[run] = std::size_t(&u - units.data());
      angle_of[run] = *angle;
      u.run_of[*angle] = run;
      PointPlan& plan = r.plans[run];
      if (force && plan.action == PointAction::Skip) plan.action = PointAction::Run;
      any = true;
      PointResult res;
      if (plan.action == PointAction::Skip) {  // finished by an earlier invocation
        res.status = "ok";
        res.reused = true;
        res.exit_code = 0;
        summary_complete((fs::path(o.out_dir) / r.runs.points[run].name).string(), &res.summary);
        finish(run, res);
        return true;
      }
      if (plan.action == PointAction::Invalid) {
        res.status = "invalid";
        res.error = plan.error;
        finish(run, res);
        return false;
      }
      pool.start(run, plan.action);
      u.running = long(run);
      say("start " + r.runs.points[run].name + (plan.note.empty() ? "" : ": " + plan.note));
      return false;
    };
    for (auto& u : units)
      while (next_run(u)) {
      }
    bool pending = false;
    for (auto& u : units) pending = pending || u.running >= 0 || (!stop_requested() && !u.stopped && r.brackets[u.point].next());
    if (!pending && pool.running() == 0) break;
    if (!any) sleep_briefly();
  }
  return r;
}

void write_bisection_outputs(const SweepSpec& s, const BisectRun& r, const std::string& out_dir) {
  SweepTable t;
  t.columns = {"point", "H", "theta_arrested_max", "theta_flowing_min", "theta_stop", "runs", "status", "fidelity"};
  std::vector<ThetaStopPoint> pts;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Bisection& b = r.brackets[i];
    double h = NAN;
    for (std::size_t k = 0; k < r.runs.points.size(); ++k)
      if (r.runs.points[k].name.rfind(s.points[i].name + "_", 0) == 0) h = r.plans[k].params.h;
    const bool ok = b.status() == "bracketed";
    auto num = [](double v) { return std::isfinite(v) ? angle_text(v) : std::string(); };
    t.rows.push_back({s.points[i].name, num(h), ok ? num(b.lo()) : "", ok ? num(b.hi()) : "",
                      ok ? num(0.5 * (b.lo() + b.hi())) : "", std::to_string(b.runs()),
                      b.status().empty() ? "not finished" : b.status(), s.fidelity_text()});
    if (ok && std::isfinite(h)) pts.push_back({h, 0.5 * (b.lo() + b.hi()), (b.hi() - b.lo()) / std::sqrt(12.0)});
  }
  write_text_atomic(out_dir + "/theta_stop.csv", t.csv());
  const ThetaStopFit f = fit_theta_stop(pts);
  nlohmann::json j = {{"form", "tan theta_stop(H) = tan theta1 + (tan theta2 - tan theta1) / (1 + H / (A d))"},
                      {"points", pts.size()},
                      {"fidelity", s.fidelity_text()}};
  if (f.ok) {
    j["theta1_deg"] = {{"value", f.theta1}, {"err", f.theta1_err}};
    j["theta2_deg"] = {{"value", f.theta2}, {"err", f.theta2_err}};
    j["A_d"] = {{"value", f.a}, {"err", f.a_err}};
    j["chi2"] = f.chi2;
    j["dof"] = f.dof;
  } else {
    j["error"] = f.error;
  }
  write_text_atomic(out_dir + "/theta_stop_fit.json", j.dump(2) + "\n");
}

}  // namespace chute
