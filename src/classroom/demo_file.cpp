#include "classroom/demo_file.hpp"

#include "io/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace chute {

namespace fs = std::filesystem;

const std::vector<DemoKeyDoc>& demo_keys() {
  static const std::vector<DemoKeyDoc> k = {
      {"demo.title", "string", "\"\"", "", "Heading of the printed summary"},
      {"demo.mu", "array of numbers", "(required)", "2 to 8 distinct values in [0, 100]",
       "Grain–grain friction of each panel, in the order shown (at least one low, one near 0.5, one high)"},
      {"demo.parallel", "integer", "2", "[1, 64]", "Runs at a time (the demo is sized for 2 cores)"},
      {"demo.threads_per_run", "integer", "1", "[1, 256]", "OpenMP threads of each run"},
      {"demo.frames", "integer", "200", "[1, 5000]",
       "Frames of the movie, at the same simulated times in every panel, ending with the shortest run"},
      {"demo.frame_interval", "number", "0.2", "[0.01, 100] sqrt(d/g)",
       "Simulated time between movie frames (0.2: a grain moves well under a diameter)"},
      {"demo.fps", "integer", "25", "[1, 60]", "Frames per second of the movie"},
      {"demo.cutaway", "boolean", "false", "", "Pictures show only the back half of the chute (its mid-plane grains)"},
      {"demo.color", "string", "\"sliding\"", "sliding, coordination, velocity", "Colouring of the pictures"},
      {"demo.panel_width", "integer", "480", "[16, 4096] px", "Width of one panel"},
      {"demo.panel_height", "integer", "360", "[16, 4096] px", "Height of one panel"},
      {"demo.override[].mu", "number", "(required)", "one of demo.mu",
       "Per-μ settings: the panel they apply to"},
      {"demo.override[].set", "array of strings", "[]", "scene \"key=value\" items",
       "Per-μ settings: scene overrides for that panel only (validated like --set)"},
  };
  return k;
}

namespace {

[[noreturn]] void unknown_key(const std::string& path) {
  std::string best;
  std::size_t bestd = 1000;
  for (const auto& k : demo_keys()) {
    const std::size_t d = edit_distance(path, k.key);
    if (d < bestd) { bestd = d; best = k.key; }
  }
  const bool close = bestd <= std::max<std::size_t>(3, path.size() / 3);
  throw SceneError(path, "unknown demo key" + (close ? " (did you mean '" + best + "'?)" : std::string()) +
                             "; docs/demo.md lists the [demo] keys");
}

std::string shown(const toml::node& n) {
  std::ostringstream o;
  if (auto s = n.as_string()) o << '"' << s->get() << '"';
  else if (n.is_table()) o << "(a table)";
  else if (n.is_array()) o << "(an array)";
  else n.visit([&](auto&& v) { o << v; });
  return o.str();
}

double number(const std::string& key, const toml::node& n, double lo, double hi) {
  if (!n.is_number()) throw SceneError(key, "value " + shown(n) + " is not a number");
  const double v = n.is_integer() ? double(n.as_integer()->get()) : n.as_floating_point()->get();
  std::ostringstream r;
  r << "[" << lo << ", " << hi << "]";
  if (!std::isfinite(v) || v < lo || v > hi)
    throw SceneError(key, "value " + shown(n) + " is out of range; allowed: a number in " + r.str());
  return v;
}

int integer(const std::string& key, const toml::node& n, int lo, int hi) {
  if (!n.is_integer()) throw SceneError(key, "value " + shown(n) + " is not an integer");
  const auto v = n.as_integer()->get();
  if (v < lo || v > hi)
    throw SceneError(key, "value " + shown(n) + " is out of range; allowed: an integer in [" + std::to_string(lo) +
                              ", " + std::to_string(hi) + "]");
  return int(v);
}

bool boolean(const std::string& key, const toml::node& n) {
  if (!n.is_boolean()) throw SceneError(key, "value " + shown(n) + " is not a boolean; allowed: true or false");
  return n.as_boolean()->get();
}

std::string string(const std::string& key, const toml::node& n, const std::vector<std::string>& choices = {}) {
  if (!n.is_string()) throw SceneError(key, "value " + shown(n) + " is not a string");
  const std::string s = n.as_string()->get();
  if (!choices.empty() && std::find(choices.begin(), choices.end(), s) == choices.end()) {
    std::string c;
    for (auto& x : choices) c += " \"" + x + "\"";
    throw SceneError(key, "value " + shown(n) + " is not a known choice; allowed: one of" + c);
  }
  return s;
}

const toml::array& array(const std::string& key, const toml::node& n) {
  if (!n.is_array()) throw SceneError(key, "value " + shown(n) + " is not an array");
  return *n.as_array();
}

// Paths in the scene part are relative to the demo file; the runs read a copy elsewhere.
void absolutize(toml::table& t, const std::string& dotted, const std::string& dir) {
  auto* n = t.at_path(dotted).node();
  if (!n || !n->is_string()) return;
  const std::string p = n->as_string()->get();
  if (p.empty() || fs::path(p).is_absolute()) return;
  *n->as_string() = (fs::path(dir) / p).lexically_normal().string();
}

}  // namespace

std::string mu_label(double mu) {
  std::ostringstream o;
  o << "mu_" << mu;
  return o.str();
}

std::vector<std::string> DemoSpec::sets_for(double m) const {
  std::ostringstream o;
  o.precision(17);
  o << "contact.mu=" << m;
  std::vector<std::string> s{o.str()};
  for (const auto& ov : overrides)
    if (ov.mu == m) s.insert(s.end(), ov.sets.begin(), ov.sets.end());
  return s;
}

DemoSpec parse_demo(const std::string& text, const std::string& source_dir, const std::string& name) {
  toml::table t;
  try {
    t = toml::parse(text);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << "demo file '" << name << "' is not valid TOML: " << e.description() << " (line " << e.source().begin.line
      << ")";
    throw SceneError("", o.str());
  }
  DemoSpec d;
  d.path = name;
  const toml::table* demo = t["demo"].as_table();
  if (!demo) throw SceneError("demo", "missing: a demo file needs a [demo] table with mu = [ ... ] (docs/demo.md)");
  bool have_mu = false;
  for (auto&& [k, n] : *demo) {
    const std::string key = "demo." + std::string(k.str());
    if (key == "demo.title") d.title = string(key, n);
    else if (key == "demo.parallel") d.parallel = integer(key, n, 1, 64);
    else if (key == "demo.threads_per_run") d.threads_per_run = integer(key, n, 1, 256);
    else if (key == "demo.frames") d.frames = integer(key, n, 1, 5000);
    else if (key == "demo.frame_interval") d.frame_interval = number(key, n, 0.01, 100.0);
    else if (key == "demo.fps") d.fps = integer(key, n, 1, 60);
    else if (key == "demo.cutaway") d.cutaway = boolean(key, n);
    else if (key == "demo.color") d.color = string(key, n, {"sliding", "coordination", "velocity"});
    else if (key == "demo.panel_width") d.panel_width = integer(key, n, 16, 4096);
    else if (key == "demo.panel_height") d.panel_height = integer(key, n, 16, 4096);
    else if (key == "demo.mu") {
      const auto& a = array(key, n);
      for (std::size_t i = 0; i < a.size(); ++i)
        d.mu.push_back(number(key + "[" + std::to_string(i) + "]", *a.get(i), 0.0, 100.0));
      if (d.mu.size() < 2 || d.mu.size() > 8)
        throw SceneError(key, "has " + std::to_string(d.mu.size()) + " values; allowed: 2 to 8 values");
      for (std::size_t i = 0; i < d.mu.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
          if (d.mu[i] == d.mu[j])
            throw SceneError(key + "[" + std::to_string(i) + "]",
                             "value " + shown(*a.get(i)) + " appears twice; allowed: distinct values");
      have_mu = true;
    } else if (key == "demo.override") {
      const auto& a = array(key, n);
      for (std::size_t i = 0; i < a.size(); ++i) {
        const std::string ik = key + "[" + std::to_string(i) + "]";
        const toml::table* it = a.get(i)->as_table();
        if (!it) throw SceneError(ik, "must be a table ([[demo.override]] blocks)");
        DemoOverride ov;
        bool has = false;
        for (auto&& [ok, on] : *it) {
          const std::string okey = ik + "." + std::string(ok.str());
          if (ok.str() == "mu") ov.mu = number(okey, on, 0.0, 100.0), has = true;
          else if (ok.str() == "set") {
            const auto& sa = array(okey, on);
            for (std::size_t j = 0; j < sa.size(); ++j)
              ov.sets.push_back(string(okey + "[" + std::to_string(j) + "]", *sa.get(j)));
          } else unknown_key("demo.override[]." + std::string(ok.str()));
        }
        if (!has) throw SceneError(ik + ".mu", "missing: say which panel (one of demo.mu) the settings apply to");
        d.overrides.push_back(ov);
      }
    } else unknown_key(key);
  }
  if (!have_mu) throw SceneError("demo.mu", "missing: list the friction coefficients, e.g. mu = [0.3, 0.5, 1.0]");
  for (std::size_t i = 0; i < d.overrides.size(); ++i)
    if (std::find(d.mu.begin(), d.mu.end(), d.overrides[i].mu) == d.mu.end()) {
      std::ostringstream o;
      o << "value " << d.overrides[i].mu << " is not one of demo.mu; allowed: a value listed in demo.mu";
      throw SceneError("demo.override[" + std::to_string(i) + "].mu", o.str());
    }
  if (t.at_path("contact.mu").node())
    throw SceneError("contact.mu", "is set per panel by demo.mu; remove it from the scene part of the demo file");
  t.erase("demo");
  absolutize(t, "base.cache_dir", source_dir);
  absolutize(t, "initial_state", source_dir);
  std::ostringstream o;
  o << "# The scene part of the demo file " << name << " (contact.mu is set per panel).\n" << t << "\n";
  d.scene_toml = o.str();
  return d;
}

DemoSpec read_demo_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw SceneError("", "demo file '" + path + "' does not exist or cannot be read");
  std::stringstream b;
  b << f.rdbuf();
  DemoSpec d = parse_demo(b.str(), fs::absolute(path).parent_path().string(), path);
  if (d.title.empty()) d.title = fs::path(path).stem().string();
  return d;
}

}  // namespace chute
