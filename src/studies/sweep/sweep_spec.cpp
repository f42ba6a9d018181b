#include "studies/sweep/sweep_spec.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "studies/sweep/sweep_axes.hpp"
#include "studies/sweep/sweep_chain.hpp"
#include "studies/sweep/sweep_names.hpp"
#include "studies/sweep/sweep_toml.hpp"
#include "io/scene.hpp"
#include "io/scene_schema.hpp"

namespace chute {

namespace fs = std::filesystem;
using namespace sweep_toml;

namespace {

constexpr std::size_t kMaxPoints = 100000;

const std::vector<std::string> kFigures = {"profiles", "phase_diagram", "mu_effect", "none"};

Fidelity parse_fidelity(const toml::node* n) {
  if (!n) return fidelity_preset("fast");
  if (n->is_string()) return fidelity_preset(n->as_string()->get(), "fidelity");
  auto t = n->as_table();
  if (!t) throw SceneError("fidelity", "must be a preset name (\"fast\", \"paper\", \"preview\") or a [fidelity] table");
  check_known(*t, "fidelity.", "fidelity.");
  Fidelity f = fidelity_preset(t->contains("preset") ? need_string(*t->get("preset"), "fidelity.preset") : "fast",
                               "fidelity.preset");
  for (auto& fld : fidelity_fields()) {
    const toml::node* v = t->get(fld.name);
    if (!v) continue;
    const std::string key = std::string("fidelity.") + fld.name;
    const double x = need_number(*v, key);
    const KeySpec* spec = find_key(fld.scene_key);
    if (spec && (x < spec->min || x > spec->max || (spec->min_open && x == spec->min)))
      throw SceneError(key, "value " + node_text(*v) + " is out of range; allowed: [" + fmt_number(spec->min) + ", " +
                                fmt_number(spec->max) + "] " + fld.unit + " (as " + fld.scene_key + ")");
    f.*fld.member = x;
    f.adjusted = true;
  }
  return f;
}

// Names of the base scene's [[stage]] blocks (empty when it uses the default protocol).
std::vector<std::string> base_stage_names(const std::string& base) {
  toml::table t;
  try {
    t = toml::parse_file(base);
  } catch (const toml::parse_error& e) {
    throw SceneError("base", "scene file '" + base + "' is not valid TOML: " + std::string(e.description()));
  }
  std::vector<std::string> names;
  if (auto arr = t["stage"].as_array())
    for (auto& item : *arr) {
      auto tb = item.as_table();
      auto nm = tb ? tb->get("name") : nullptr;
      names.push_back(nm && nm->is_string() ? nm->as_string()->get() : "stage");
    }
  return names;
}

bool axis_has(const SweepAxis& a, const std::string& key_or_name) {
  return a.name == key_or_name || std::find(a.keys.begin(), a.keys.end(), key_or_name) != a.keys.end();
}

void parse_plot(SweepSpec& s, const toml::node* n) {
  // Defaults: x is the innermost axis, series the one before it.
  if (!s.axes.empty()) s.plot.x = s.axes.back().keys.front();
  if (s.axes.size() >= 2) s.plot.series = s.axes[s.axes.size() - 2].keys.front();
  if (!n) return;
  auto t = n->as_table();
  if (!t) throw SceneError("plot", "must be a table");
  check_known(*t, "plot.", "plot.");
  auto axis_key = [&](const std::string& field) -> std::string {
    const std::string v = need_string(*t->get(field), "plot." + field);
    if (v.empty()) return v;
    for (auto& a : s.axes)
      if (axis_has(a, v)) return a.keys.front();
    throw SceneError("plot." + field, "value \"" + v + "\" is not a varied key or axis name of this sweep");
  };
  if (t->contains("x")) s.plot.x = axis_key("x");
  if (t->contains("series")) s.plot.series = axis_key("series");
  if (auto sel = (*t)["select"].as_table()) {
    for (auto&& [k, v] : *sel) {
      const std::string key(k.str());
      const SweepAxis* axis = nullptr;
      for (auto& a : s.axes)
        if (axis_has(a, key)) axis = &a;
      if (!axis) throw SceneError("plot.select." + key, "is not a varied key or axis name of this sweep");
      if (!is_scalar(v)) throw SceneError("plot.select." + key, "must be a single value");
      const std::string want = plain_value(node_text(v));
      bool found = false;
      for (auto& vals : axis->values) found = found || plain_value(vals.front()) == want;
      if (!found) throw SceneError("plot.select." + key, "value " + want + " is not one of the values this sweep varies");
      s.plot.select.emplace_back(axis->keys.front(), want);
    }
  } else if (t->contains("select")) {
    throw SceneError("plot.select", "must be a table of varied key = value");
  }
}

void expand_points(SweepSpec& s, const std::vector<std::string>& head) {
  double total = 1;
  for (auto& a : s.axes) total *= double(a.size());
  if (total > double(kMaxPoints))
    throw SceneError("vary", "gives " + fmt_number(total) + " points; at most " + std::to_string(kMaxPoints));
  std::vector<std::size_t> idx(s.axes.size(), 0);
  std::set<std::string> names;
  for (std::size_t p = 0; p < std::size_t(total); ++p) {
    SweepPoint pt;
    pt.sets = head;
    std::string name;
    for (std::size_t a = 0; a < s.axes.size(); ++a) {
      const SweepAxis& ax = s.axes[a];
      if (!name.empty()) name += "_";
      name += ax.name + ax.labels[idx[a]];
      pt.axis_index.push_back(idx[a]);
      for (std::size_t k = 0; k < ax.keys.size(); ++k) {
        pt.sets.push_back(ax.keys[k] + "=" + ax.values[idx[a]][k]);
        pt.varied.emplace_back(ax.keys[k], ax.values[idx[a]][k]);
      }
    }
    pt.name = name.empty() ? "base" : name;
    if (!names.insert(pt.name).second)
      throw SceneError("vary", "two points are both named \"" + pt.name + "\"; give the axes distinct labels = [...]");
    // The run's own name: its folder's name.
    pt.sets.push_back("name=\"" + s.name + "-" + pt.name + "\"");
    s.points.push_back(std::move(pt));
    for (std::size_t a = s.axes.size(); a-- > 0;) {  // odometer: the last axis turns fastest
      if (++idx[a] < s.axes[a].size()) break;
      idx[a] = 0;
    }
  }
}

SweepSpec parse(const toml::table& t, const std::string& dir, const std::string& stem, const std::string& preset) {
  check_known(t, "", "");
  SweepSpec s;
  s.name = t.contains("name") ? need_string(*t.get("name"), "name") : stem;
  if (!is_folder_safe(s.name))
    throw SceneError("name", "value \"" + s.name + "\" must use only letters, digits and . _ + -");
  if (t.contains("description")) s.description = need_string(*t.get("description"), "description");
  if (!t.contains("base")) throw SceneError("base", "is missing: name the base scene (a path relative to the sweep file)");
  const std::string base = need_string(*t.get("base"), "base");
  s.base_scene = fs::path(base).is_absolute() ? base : (fs::path(dir) / base).lexically_normal().string();
  if (!fs::is_regular_file(s.base_scene))
    throw SceneError("base", "scene file '" + s.base_scene + "' does not exist");
  const std::string fig = t.contains("figure") ? need_string(*t.get("figure"), "figure") : "profiles";
  if (std::find(kFigures.begin(), kFigures.end(), fig) == kFigures.end()) {
    const std::string near = nearest_word(fig, kFigures);
    throw SceneError("figure", "value \"" + fig + "\" is not a known figure" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
                                   "; allowed: one of \"profiles\" \"phase_diagram\" \"mu_effect\" \"none\"");
  }
  s.figure = fig == "profiles" ? SweepFigure::Profiles
             : fig == "phase_diagram" ? SweepFigure::PhaseDiagram
             : fig == "mu_effect" ? SweepFigure::MuEffect : SweepFigure::None;
  s.fidelity = preset.empty() ? parse_fidelity(t.get("fidelity")) : fidelity_preset(preset, "--fidelity");

  std::vector<std::pair<std::string, std::string>> fixed;
  if (auto st = t["set"].as_table()) flatten_set(*st, "", fixed);
  else if (t.contains("set")) throw SceneError("set", "must be a table of scene key = value");
  if (auto arr = t["vary"].as_array()) {
    if (!arr->is_array_of_tables()) throw SceneError("vary", "must be [[vary]] blocks");
    for (std::size_t i = 0; i < arr->size(); ++i) s.axes.push_back(parse_axis(*arr->get(i)->as_table(), i));
  } else if (t.contains("vary")) {
    throw SceneError("vary", "must be [[vary]] blocks");
  }
  for (std::size_t i = 0, chains = 0; i < s.axes.size(); ++i)
    if (s.axes[i].chain && ++chains > 1)
      throw SceneError("vary[" + std::to_string(i) + "].chain", "a sweep has at most one chain axis");
  std::set<std::string> varied;
  for (std::size_t i = 0; i < s.axes.size(); ++i)
    for (auto& k : s.axes[i].keys)
      if (!varied.insert(k).second) throw SceneError("vary[" + std::to_string(i) + "]", "varies " + k + " a second time");
  for (auto& [k, v] : fixed) {
    if (varied.count(k)) throw SceneError("set." + k, "is also varied; remove it from [set] or from [[vary]]");
    s.fixed.push_back(k + "=" + v);
  }
  parse_plot(s, t.get("plot"));
  s.bisect = parse_bisect(t.get("bisect"));
  for (auto& k : s.bisect.keys) {
    if (varied.count(k)) throw SceneError("bisect.keys", k + " is also varied; the bisection sets it");
    for (auto& [fk, fv] : fixed)
      if (fk == k) throw SceneError("bisect.keys", k + " is also in [set]; the bisection sets it");
  }
  for (std::size_t i = 0; s.bisect.enabled && i < s.axes.size(); ++i)
    if (s.axes[i].chain) throw SceneError("vary[" + std::to_string(i) + "].chain", "a bisection runs its own chains; remove chain");

  // Overrides in order: fidelity, then [set], then the point's values (later ones win).
  s.stage_names = base_stage_names(s.base_scene);
  std::vector<std::string> head = fidelity_overrides(s.fidelity, s.stage_names);
  head.insert(head.end(), s.fixed.begin(), s.fixed.end());
  expand_points(s, head);
  build_chains(s);
  return s;
}

}  // namespace

const char* to_string(SweepFigure f) {
  switch (f) {
    case SweepFigure::Profiles: return "profiles";
    case SweepFigure::PhaseDiagram: return "phase_diagram";
    case SweepFigure::MuEffect: return "mu_effect";
    case SweepFigure::None: return "none";
  }
  return "?";
}

const std::vector<SweepKey>& sweep_keys() {
  static const std::vector<SweepKey> k = {
      {"name", "string", "Name of the sweep (default: the file name); the default output folder is sweeps/<name>-<fidelity>"},
      {"description", "string", "What the sweep reproduces (free text)"},
      {"base", "string", "The base scene, a path relative to the sweep file (required)"},
      {"figure", "string", "What it makes: \"profiles\", \"phase_diagram\", \"mu_effect\" or \"none\""},
      {"fidelity", "string or table", "A preset (\"fast\" default, \"paper\", \"preview\") or a [fidelity] table"},
      {"fidelity.preset", "string", "The preset the table starts from (default \"fast\")"},
      {"fidelity.k_n", "number", "Normal stiffness, mg/d (sets contact.k_n)"},
      {"fidelity.n_c", "number", "Steps per contact time (sets time.n_c)"},
      {"fidelity.lx", "number", "Box length, d (sets box.lx)"},
      {"fidelity.ly", "number", "Box width, d (sets box.ly)"},
      {"fidelity.erase_duration", "number", "Time at the erase angle (protocol.erase_duration or the stage named erase)"},
      {"fidelity.relax_duration", "number", "Time at θ before averaging (protocol.relax_duration or the stage named relax)"},
      {"fidelity.measure_duration", "number", "Averaging time (protocol.measure_duration or the stage named measure)"},
      {"set", "table", "Scene keys fixed for every point (nested tables or quoted dotted keys)"},
      {"vary", "array of tables", "[[vary]] blocks, one per axis; axes combine as a product, the last turning fastest"},
      {"vary[].key", "string", "The scene key this axis varies"},
      {"vary[].keys", "list of strings", "Several scene keys that all take each value (e.g. the θ of two stages)"},
      {"vary[].zip", "table", "key = [values] lists that advance together (same length)"},
      {"vary[].values", "list", "The values (numbers, strings or booleans)"},
      {"vary[].range", "table", "{from, to, step}: from, from + step, ... up to to (inclusive)"},
      {"vary[].range.from", "number", "First value"},
      {"vary[].range.to", "number", "Last value (included when on the grid)"},
      {"vary[].range.step", "number", "Spacing, positive"},
      {"vary[].name", "string", "Short name in point folder names (default: H, theta, mu, kn, ... or the key's last part)"},
      {"vary[].labels", "list of strings", "Text of each value in folder names and legends (default: the value)"},
      {"bisect", "table", "θ_stop by bisection instead of a grid: for every [[vary]] point, the angle below which the flow stops"},
      {"bisect.keys", "list of strings", "The scene keys that hold the angle (the θ of every stage)"},
      {"bisect.name", "string", "Name of the angle in run folder names (default theta)"},
      {"bisect.from", "number", "The steepest angle, where the flow must run (default 30)"},
      {"bisect.to", "number", "The lowest angle considered (default 16)"},
      {"bisect.width", "number", "Width of the final bracket: θ_stop to ± width/2 (default 0.5)"},
      {"vary[].chain", "boolean", "A continuation chain: the points run in order, each from the previous one's final state (no erase stage)"},
      {"vary[].start", "number", "Chains: the value the chain starts from, running outward from it (default: the largest value, running down)"},
      {"plot", "table", "What the overlay plots show"},
      {"plot.x", "string", "Varied key (or axis name) on the x axis of depth-average panels (default: the last axis)"},
      {"plot.series", "string", "Varied key that separates series (default: the axis before the last)"},
      {"plot.select", "table", "varied key = value: the points whose profiles are overlaid (default: all)"},
  };
  return k;
}

std::string plain_value(const std::string& text) {
  toml::table t;
  try {
    t = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    return text;
  }
  const toml::node& n = *t.get("v");
  if (n.is_string()) return n.as_string()->get();
  if (n.is_number()) {
    std::ostringstream o;
    o.precision(10);
    o << (n.is_integer() ? double(n.as_integer()->get()) : n.as_floating_point()->get());
    return o.str();
  }
  return node_text(n);
}

std::string SweepSpec::fidelity_text() const {
  std::set<std::string> varied, fixed_keys;
  for (auto& a : axes) varied.insert(a.keys.begin(), a.keys.end());
  for (auto& kv : fixed) fixed_keys.insert(kv.substr(0, kv.find('=')));
  return fidelity_label(fidelity, varied, fixed_keys);
}

bool SweepSpec::is_varied(const std::string& key) const {
  for (auto& a : axes)
    if (std::find(a.keys.begin(), a.keys.end(), key) != a.keys.end()) return true;
  return false;
}

SweepSpec SweepSpec::from_file(const std::string& path, const std::string& fidelity_preset_name) {
  if (!fs::is_regular_file(path)) throw SceneError("", "sweep file '" + path + "' does not exist");
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << "sweep file '" << path << "' is not valid TOML: " << e.description() << " (line " << e.source().begin.line
      << ", column " << e.source().begin.column << ")";
    throw SceneError("", o.str());
  }
  SweepSpec s = parse(t, fs::absolute(path).parent_path().string(), fs::path(path).stem().string(), fidelity_preset_name);
  s.path = fs::absolute(path).string();
  return s;
}

SweepSpec SweepSpec::from_string(const std::string& text, const std::string& dir, const std::string& name,
                                 const std::string& fidelity_preset_name) {
  toml::table t;
  try {
    t = toml::parse(text);
  } catch (const toml::parse_error& e) {
    throw SceneError("", std::string("sweep is not valid TOML: ") + std::string(e.description()));
  }
  return parse(t, dir, name, fidelity_preset_name);
}

}  // namespace chute
