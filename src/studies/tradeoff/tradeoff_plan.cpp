#include "studies/tradeoff/tradeoff_plan.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "run/configure.hpp"
#include "studies/sweep/sweep_fidelity.hpp"
#include "io/scene.hpp"
#include "model/number_text.hpp"

namespace chute {

namespace fs = std::filesystem;

namespace {

// Folder names and settings (labels): six digits, names stable for a study that is resumed.
// Values set in the runs' scenes and in messages: the shortest exact form (number_text), so
// that a run has the box and stiffness that tradeoff.csv reports.
std::string num_text(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}
std::string exact(double v) { return number_text(v); }

// Folder-name text: no '/' and no '+'.
std::string folder_text(std::string s) {
  for (char& c : s)
    if (c == '/') c = '-';
  s.erase(std::remove(s.begin(), s.end(), '+'), s.end());
  return s;
}

void check_ladder(const std::string& axis, const std::vector<double>& v, double lo, double hi, const char* what) {
  if (v.empty()) throw SceneError("--" + axis, "the ladder is empty; allowed: one or more " + std::string(what));
  for (double x : v)
    if (!std::isfinite(x) || x < lo || x > hi)
      throw SceneError("--" + axis, "value " + exact(x) + " is out of range; allowed: " + what + " in [" + exact(lo) +
                                        ", " + exact(hi) + "]");
}

double scene_duration(const Scene& sc, const char* stage, const char* key) {
  for (std::size_t i = 0; i < sc.stage_count(); ++i)
    if (sc.stage_str(i, "name") == stage) return sc.stage_num(i, "duration");
  if (sc.stage_count() > 0)
    throw SceneError("stage", std::string("the scene has [[stage]] blocks but none named \"") + stage +
                                  "\"; the study sets the relaxation and averaging times of the stages named "
                                  "\"relax\" and \"measure\" (or use the default protocol)");
  return sc.num(key);
}

}  // namespace

const std::vector<std::string>& tradeoff_axis_names() {
  static const std::vector<std::string> n = {"k_n", "n_c", "box", "t_avg"};
  return n;
}

std::string stiffness_label(double k) {
  const double ratio = kPaperStiffness / k;
  const double r = std::round(ratio);
  if (r >= 1 && std::abs(ratio - r) < 1e-9 * ratio) return r == 1 ? "k0" : "k0/" + num_text(r);
  return num_text(k);
}

namespace {

// Warm start: one preparation run per distinct box; each point learns its run.
void add_preparation_runs(TradeoffPlan& p, const TradeoffOptions& o, const Scene& sc,
                          const std::vector<std::string>& stages) {
  std::vector<std::pair<double, double>> boxes;  // of each preparation run
  for (auto& t : p.points) {
    int found = -1;
    for (std::size_t k = 0; k < boxes.size(); ++k)
      if (boxes[k].first == t.lx && boxes[k].second == t.ly) found = int(k);
    if (found < 0) {
      SweepPoint pp;
      pp.name = "prepare_" + folder_text(num_text(t.lx)) + "x" + folder_text(num_text(t.ly));
      pp.sets = {"box.lx=" + exact(t.lx), "box.ly=" + exact(t.ly),
                 "contact.k_n=" + exact(o.prepare_k_n > 0 ? o.prepare_k_n : sc.num("contact.k_n")),
                 "time.n_c=" + exact(o.prepare_n_c), "time.dt=0"};
      for (auto& kv : fidelity_field_overrides("relax_duration", o.prepare, stages)) pp.sets.push_back(kv);
      for (auto& kv : fidelity_field_overrides("measure_duration", 0.0, stages)) pp.sets.push_back(kv);
      pp.sets.push_back("name=\"" + p.name + "-" + pp.name + "\"");
      pp.varied = {{"box", num_text(t.lx) + " x " + num_text(t.ly)}};
      boxes.emplace_back(t.lx, t.ly);
      found = int(p.prepare.points.size());
      p.prepare.points.push_back(pp);
    }
    t.prepare = found;
  }
}

// The study's runs as points of the ladder sweep: their overrides of the scene.
void add_ladder_points(TradeoffPlan& p, const std::vector<std::string>& stages, const std::string& out_dir,
                       bool link_prepared) {
  for (const auto& t : p.points) {
    SweepPoint pt;
    pt.name = t.name;
    pt.sets = {"contact.k_n=" + exact(t.k_n), "time.n_c=" + exact(t.n_c), "time.dt=0", "box.lx=" + exact(t.lx),
               "box.ly=" + exact(t.ly)};
    for (auto& kv : fidelity_field_overrides("measure_duration", t.t_avg, stages)) pt.sets.push_back(kv);
    for (auto& kv : fidelity_field_overrides("relax_duration", t.t_relax, stages)) pt.sets.push_back(kv);
    if (t.prepare >= 0) {
      for (auto& kv : fidelity_field_overrides("erase_duration", 0.0, stages)) pt.sets.push_back(kv);
      if (link_prepared) {
        const fs::path st = fs::absolute(fs::path(out_dir) / p.prepare.points[std::size_t(t.prepare)].name /
                                         "final_state.h5").lexically_normal();
        pt.sets.push_back("initial_state=\"" + st.string() + "\"");
      }
    }
    pt.sets.push_back("name=\"" + p.name + "-" + t.name + "\"");
    pt.varied = {{"point", t.name}};
    p.ladder.points.push_back(pt);
  }
}

}  // namespace

TradeoffPlan plan_tradeoff(const std::string& scene_path, const TradeoffOptions& o, const std::string& out_dir,
                           bool link_prepared) {
  for (const auto& a : o.axes)
    if (std::find(tradeoff_axis_names().begin(), tradeoff_axis_names().end(), a) == tradeoff_axis_names().end())
      throw SceneError("--axes", "unknown axis \"" + a + "\"; allowed: k_n, n_c, box, t_avg");
  check_ladder("k-n", o.k_n, 1.0, 1e10, "stiffnesses (mg/d)");
  check_ladder("n-c", o.n_c, 1.0, 1e6, "steps per contact time");
  check_ladder("box", o.box, 1e-3, 100.0, "fractions of the scene's base area");
  check_ladder("t-avg", o.t_avg, 1e-3, 100.0, "fractions of the scene's averaging time");
  if (!(o.prepare >= 0)) throw SceneError("--prepare", "value " + exact(o.prepare) + " is negative");

  TradeoffPlan p;
  std::error_code ec;
  p.scene = fs::absolute(scene_path, ec).lexically_normal().string();
  const Scene sc = Scene::from_file(p.scene);
  p.name = sc.name();
  p.lx = sc.num("box.lx");
  p.ly = sc.num("box.ly");
  p.t_measure = scene_duration(sc, "measure", "protocol.measure_duration");
  p.t_relax = o.relax >= 0 ? o.relax : scene_duration(sc, "relax", "protocol.relax_duration");
  std::vector<std::string> stages;
  for (std::size_t i = 0; i < sc.stage_count(); ++i) stages.push_back(sc.stage_str(i, "name"));
  // γ_n must follow k_n so that every fidelity has the same restitution: restitution damping
  // derives it per pair, per_mass damping from e_n unless the scene fixes contact.gamma_n.
  const bool varies_k = std::find(o.axes.begin(), o.axes.end(), "k_n") != o.axes.end() || o.k_n.size() == 1;
  if (varies_k && sc.str("contact.damping") == "per_mass" && sc.num("contact.gamma_n") > 0)
    throw SceneError("contact.gamma_n", "value " + exact(sc.num("contact.gamma_n")) +
                                            " fixes the damping, so e_n would change with k_n across the study; "
                                            "allowed: 0 (derive γ_n from e_n at every stiffness)");
  const bool warm = o.prepare > 0;
  if (warm && sc.stage_count() > 0) {
    bool has_erase = false;
    for (auto& n : stages) has_erase = has_erase || n == "erase";
    if (!has_erase)
      throw SceneError("--prepare", "a warm start skips the erase stage, but the scene's [[stage]] blocks have none "
                                    "named \"erase\"; name it so or use the default protocol");
  }

  // The reference, then each axis's other values (a value equal to the reference's is skipped).
  TradeoffPoint ref;
  ref.name = "reference";
  ref.setting = "reference";
  ref.k_n = o.k_n[0];
  ref.n_c = o.n_c[0];
  ref.lx = p.lx * std::sqrt(o.box[0]);
  ref.ly = p.ly * std::sqrt(o.box[0]);
  ref.t_avg = p.t_measure * o.t_avg[0];
  ref.t_relax = p.t_relax;
  p.points.push_back(ref);
  auto has = [&](const std::string& a) { return std::find(o.axes.begin(), o.axes.end(), a) != o.axes.end(); };
  // One point per rung of an axis after the first (the reference's), skipping rungs equal to it.
  auto ladder = [&](const char* axis, const std::vector<double>& rungs, auto&& set) {
    if (!has(axis)) return;
    for (std::size_t i = 1; i < rungs.size(); ++i) {
      if (rungs[i] == rungs[0]) continue;
      TradeoffPoint t = ref;
      t.axis = axis;
      set(t, rungs[i]);
      p.points.push_back(t);
    }
  };
  ladder("k_n", o.k_n, [&](TradeoffPoint& t, double k) {
    t.k_n = k;
    t.name = "kn_" + folder_text(stiffness_label(k));
    t.setting = "k_n = " + stiffness_label(k);
  });
  ladder("n_c", o.n_c, [&](TradeoffPoint& t, double n) {
    t.n_c = n;
    t.name = "nc_" + folder_text(num_text(n));
    t.setting = "n_c = " + num_text(n);
  });
  ladder("box", o.box, [&](TradeoffPoint& t, double f) {
    t.lx = p.lx * std::sqrt(f);
    t.ly = p.ly * std::sqrt(f);
    t.name = "box_" + folder_text(num_text(f));
    t.setting = "box " + num_text(t.lx) + " x " + num_text(t.ly) + " d (" + num_text(f) + " of the area)";
  });
  ladder("t_avg", o.t_avg, [&](TradeoffPoint& t, double f) {
    t.t_avg = p.t_measure * f;
    t.name = "tavg_" + folder_text(num_text(f));
    t.setting = "averaging " + num_text(t.t_avg) + " (" + num_text(f) + " of it)";
  });

  auto make_spec = [&](const std::string& name) {
    SweepSpec s;
    s.path = p.scene;
    s.name = name;
    s.description = "speed-accuracy study of " + p.name;
    s.base_scene = p.scene;
    s.figure = SweepFigure::None;
    s.fidelity.preset = "scene";
    return s;
  };
  p.prepare = make_spec(p.name + "-prepare");
  p.ladder = make_spec(p.name + "-tradeoff");

  if (warm) add_preparation_runs(p, o, sc, stages);
  add_ladder_points(p, stages, out_dir, link_prepared);
  return p;
}

}  // namespace chute
