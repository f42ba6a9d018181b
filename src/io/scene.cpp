#include "io/scene.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "io/scene_schema.hpp"
#include "model/number_text.hpp"

namespace chute {

namespace fs = std::filesystem;

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

namespace {

std::string fmt_num(double v) { return number_text(v); }

// Integer keys' ranges print as integers (2147483647, not 2.14748e+09).
std::string range_num(const KeySpec& k, double v) {
  return k.type == KeyType::Integer ? integer_text(v) : number_text(v);
}

// ---- TOML text with every number in its shortest round-trip form ----
// (toml++ prints doubles with 17 digits: 0.3 as 0.29999999999999999.)
std::string toml_string(const std::string& v) {
  std::string o = "\"";
  for (unsigned char c : v) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          o += b;
        } else {
          o += char(c);
        }
    }
  }
  return o + "\"";
}

std::string toml_value(const toml::node& n);

std::string toml_array(const toml::array& a) {
  std::string o = "[";
  for (std::size_t i = 0; i < a.size(); ++i) o += (i ? ", " : "") + toml_value(*a.get(i));
  return o + "]";
}

std::string toml_float(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string t = number_text(v);
  // A float must stay a float when read back: "3" would be an integer.
  if (t.find_first_of(".en") == std::string::npos) t += ".0";
  return t;
}

std::string toml_value(const toml::node& n) {
  if (auto s = n.as_string()) return toml_string(s->get());
  if (auto i = n.as_integer()) return std::to_string(i->get());
  if (auto f = n.as_floating_point()) return toml_float(f->get());
  if (auto b = n.as_boolean()) return b->get() ? "true" : "false";
  if (auto a = n.as_array()) return toml_array(*a);
  std::ostringstream o;  // dates and times: toml++'s own form
  n.visit([&](auto&& v) { o << v; });
  return o.str();
}

std::string toml_key(const std::string& k) {
  const bool bare = !k.empty() && std::all_of(k.begin(), k.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-';
  });
  return bare ? k : toml_string(k);
}

// Scalars and arrays of values first, then sub-tables, then arrays of tables.
void toml_table(std::ostringstream& o, const toml::table& t, const std::string& prefix) {
  for (auto&& [k, v] : t)
    if (!v.is_table() && !(v.is_array() && v.as_array()->is_array_of_tables() && !v.as_array()->empty()))
      o << toml_key(std::string(k.str())) << " = " << toml_value(v) << "\n";
  for (auto&& [k, v] : t)
    if (auto sub = v.as_table()) {
      const std::string name = prefix + toml_key(std::string(k.str()));
      o << "\n[" << name << "]\n";
      toml_table(o, *sub, name + ".");
    }
  for (auto&& [k, v] : t)
    if (auto arr = v.as_array(); arr && arr->is_array_of_tables() && !arr->empty()) {
      const std::string name = prefix + toml_key(std::string(k.str()));
      for (std::size_t i = 0; i < arr->size(); ++i) {
        o << "\n[[" << name << "]]\n";
        toml_table(o, *arr->get(i)->as_table(), name + ".");
      }
    }
}

std::string node_text(const toml::node& n) {
  std::ostringstream o;
  if (auto s = n.as_string()) o << '"' << s->get() << '"';
  else if (n.is_table()) o << "(a table)";
  else if (n.is_array()) o << "(an array)";
  else n.visit([&](auto&& v) { o << v; });
  return o.str();
}

std::string allowed_text(const KeySpec& k) {
  switch (k.type) {
    case KeyType::Number:
    case KeyType::Integer:
      return std::string(k.type == KeyType::Integer ? "an " : "a ") + type_name(k.type) + " in " + (k.min_open ? "(" : "[") +
             range_num(k, k.min) + ", " + range_num(k, k.max) + "]" + (k.unit.empty() ? "" : " " + k.unit);
    case KeyType::Bool: return "true or false";
    case KeyType::String:
      if (k.choices.empty()) return "a string";
      {
        std::string s = "one of";
        for (auto& c : k.choices) s += " \"" + c + "\"";
        return s;
      }
  }
  return "";
}

void check_value(const std::string& path, const KeySpec& k, const toml::node& n) {
  const std::string shown = node_text(n);
  auto bad = [&](const std::string& why) {
    throw SceneError(path, "value " + shown + " " + why + "; allowed: " + allowed_text(k));
  };
  switch (k.type) {
    case KeyType::Number: {
      if (!n.is_number()) bad("is not a number");
      const double v = n.is_integer() ? double(n.as_integer()->get()) : n.as_floating_point()->get();
      if (!std::isfinite(v)) bad("is not finite");
      if (v < k.min || v > k.max || (k.min_open && v == k.min)) bad("is out of range");
      break;
    }
    case KeyType::Integer: {
      if (!n.is_integer()) bad("is not an integer");
      const double v = double(n.as_integer()->get());
      if (v < k.min || v > k.max) bad("is out of range");
      break;
    }
    case KeyType::Bool:
      if (!n.is_boolean()) bad("is not a boolean");
      break;
    case KeyType::String:
      if (!n.is_string()) bad("is not a string");
      if (!k.choices.empty() &&
          std::find(k.choices.begin(), k.choices.end(), n.as_string()->get()) == k.choices.end())
        bad("is not a known choice");
      break;
  }
}

void unknown(const std::string& path) {
  const std::string near = nearest_key(path);
  throw SceneError(path, "unknown key" + (near.empty() ? std::string() : " (did you mean '" + near + "'?)") +
                             "; `chutelab keys` lists every key");
}

// Walks the user's table: every leaf must be a schema key of the right type and range.
void validate_table(const toml::table& t, const std::string& prefix) {
  for (auto&& [key, node] : t) {
    const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (path == "stage") {
      auto arr = node.as_array();
      if (!arr || !arr->is_array_of_tables())
        throw SceneError("stage", "must be an array of tables ([[stage]] blocks)");
      for (std::size_t i = 0; i < arr->size(); ++i)
        for (auto&& [sk, sn] : *arr->get(i)->as_table()) {
          const std::string sp = "stage[]." + std::string(sk.str());
          const std::string shown = "stage[" + std::to_string(i) + "]." + std::string(sk.str());
          const KeySpec* spec = find_key(sp);
          if (!spec) unknown(shown);
          check_value(shown, *spec, sn);
        }
      continue;
    }
    bool section = false;  // path names a [section] of the schema
    for (auto& k : scene_schema())
      if (k.path.rfind(path + ".", 0) == 0) section = true;
    const KeySpec* spec = find_key(path);
    if (auto sub = node.as_table(); sub && !spec) {
      if (!section) unknown(path);
      validate_table(*sub, path);
      continue;
    }
    if (!spec && section)
      throw SceneError(path, "value " + node_text(node) + " given for a section; allowed: a [" + path +
                                 "] table of keys (`chutelab keys` lists them)");
    if (!spec) unknown(path);
    check_value(path, *spec, node);
  }
}

toml::table& ensure_table(toml::table& root, const std::string& dotted_parent) {
  toml::table* t = &root;
  std::size_t pos = 0;
  while (pos < dotted_parent.size()) {
    auto dot = dotted_parent.find('.', pos);
    const std::string part = dotted_parent.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
    if (!t->contains(part)) t->insert(part, toml::table{});
    auto next = (*t)[part].as_table();
    if (!next) throw SceneError(dotted_parent, "is not a table");
    t = next;
    if (dot == std::string::npos) break;
    pos = dot + 1;
  }
  return *t;
}

}  // namespace

std::string nearest_key(const std::string& path) {
  std::string best;
  std::size_t bestd = 1000;
  for (const auto& k : scene_schema()) {
    std::size_t d = edit_distance(path, k.path);
    // Also match on the last segment ("mu" -> "contact.mu").
    auto dot = k.path.rfind('.');
    if (dot != std::string::npos) d = std::min(d, edit_distance(path, k.path.substr(dot + 1)) + 1);
    if (d < bestd) { bestd = d; best = k.path; }
  }
  return bestd <= std::max<std::size_t>(3, path.size() / 3) ? best : "";
}

void Scene::apply_override(toml::table& t, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError("--set", "'" + kv + "' is not of the form key=value");
  std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{};
    parsed.insert("v", value);  // a bare word is a string
  }
  // stage[2].theta_deg or stage.2.theta_deg address a custom stage.
  std::string k2 = key;
  std::replace(k2.begin(), k2.end(), '[', '.');
  k2.erase(std::remove(k2.begin(), k2.end(), ']'), k2.end());
  if (k2.rfind("stage.", 0) == 0) {
    const auto d2 = k2.find('.', 6);
    if (d2 == std::string::npos) throw SceneError(key, "expected stage[N].key");
    std::size_t idx = 0;
    try {
      idx = std::stoul(k2.substr(6, d2 - 6));
    } catch (...) {
      throw SceneError(key, "expected stage[N].key with N a number");
    }
    auto arr = t["stage"].as_array();
    if (!arr || idx >= arr->size())
      throw SceneError(key, "there is no custom stage " + std::to_string(idx) + " in the scene");
    arr->get(idx)->as_table()->insert_or_assign(k2.substr(d2 + 1), *parsed["v"].node());
    return;
  }
  const auto dot = key.rfind('.');
  toml::table& parent = dot == std::string::npos ? t : ensure_table(t, key.substr(0, dot));
  parent.insert_or_assign(dot == std::string::npos ? key : key.substr(dot + 1), *parsed["v"].node());
}

Scene Scene::from_file(const std::string& path, const std::vector<std::string>& overrides) {
  if (!fs::exists(path)) throw SceneError("", "scene file '" + path + "' does not exist");
  Scene s;
  try {
    s.user_ = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << "scene file '" << path << "' is not valid TOML: " << e.description() << " (line "
      << e.source().begin.line << ", column " << e.source().begin.column << ")";
    throw SceneError("", o.str());
  }
  for (auto& kv : overrides) apply_override(s.user_, kv);
  s.name_ = fs::path(path).stem().string();
  s.dir_ = fs::absolute(fs::path(path)).parent_path().string();
  s.validate_and_resolve();
  return s;
}

Scene Scene::from_string(const std::string& text, const std::vector<std::string>& overrides,
                         const std::string& name) {
  Scene s;
  try {
    s.user_ = toml::parse(text);
  } catch (const toml::parse_error& e) {
    throw SceneError("", std::string("scene is not valid TOML: ") + std::string(e.description()));
  }
  for (auto& kv : overrides) apply_override(s.user_, kv);
  s.name_ = name;
  s.dir_ = fs::current_path().string();
  s.validate_and_resolve();
  return s;
}

Scene Scene::from_resolved(const std::string& text) {
  Scene s;
  try {
    s.user_ = toml::parse(text);
  } catch (const toml::parse_error& e) {
    throw SceneError("", std::string("resolved scene is not valid TOML: ") + std::string(e.description()));
  }
  s.resolved_input_ = true;
  s.name_ = "scene";
  s.dir_ = fs::current_path().string();
  s.validate_and_resolve();
  return s;
}

void Scene::validate_and_resolve() {
  validate_table(user_, "");
  resolved_ = user_;
  const bool custom_stages = user_.contains("stage");
  for (const auto& k : scene_schema()) {
    if (k.path.rfind("stage[]", 0) == 0) continue;
    // Custom stages replace the default protocol: its keys are not filled in (nor allowed).
    if (custom_stages && k.path.rfind("protocol.", 0) == 0) continue;
    const auto dot = k.path.rfind('.');
    toml::table& parent = dot == std::string::npos ? resolved_ : ensure_table(resolved_, k.path.substr(0, dot));
    const std::string leaf = dot == std::string::npos ? k.path : k.path.substr(dot + 1);
    if (!parent.contains(leaf)) {
      auto def = toml::parse("v = " + k.def);
      parent.insert(leaf, *def["v"].node());
    }
  }
  if (auto arr = resolved_["stage"].as_array())
    for (auto& item : *arr)
      for (const auto& k : scene_schema()) {
        if (k.path.rfind("stage[].", 0) != 0) continue;
        const std::string leaf = k.path.substr(8);
        auto* tbl = item.as_table();
        if (!tbl->contains(leaf)) tbl->insert(leaf, *toml::parse("v = " + k.def)["v"].node());
      }
  if (str("name").empty()) resolved_.insert_or_assign("name", name_);
  else name_ = str("name");
  // The name becomes the default run folder runs/<name>: one plain path component.
  if (name_.empty() || name_ == "." || name_ == ".." || name_.find('/') != std::string::npos ||
      std::any_of(name_.begin(), name_.end(), [](unsigned char ch) { return ch < 0x20; }))
    throw SceneError("name", "value \"" + name_ + "\" cannot name a run folder; allowed: a name without '/' "
                             "or control characters, other than \".\" and \"..\"");

  // Cross-key rules.
  if (num("grains.d_min") > num("grains.d_max"))
    throw SceneError("grains.d_min", "value " + fmt_num(num("grains.d_min")) +
                                         " exceeds grains.d_max = " + fmt_num(num("grains.d_max")));
  if (num("time.dt") > 0 && num("time.n_c") > 0)
    throw SceneError("time.dt", "value " + fmt_num(num("time.dt")) + " and time.n_c = " + fmt_num(num("time.n_c")) +
                                    " are both given; allowed: one of the two");
  if (resolved_input_) return;  // the rules below ask what the user wrote: already passed
  if (stage_count() > 0)
    for (const char* k : {"protocol.erase_theta_deg", "protocol.erase_duration",
                          "protocol.relax_duration", "protocol.measure_duration"})
      if (is_set(k))
        throw SceneError(k, "custom [[stage]] blocks replace the default protocol; remove " +
                                std::string(k) + " or the [[stage]] blocks");
  if (str("contact.damping") != "per_mass" && num("contact.gamma_n") > 0)
    throw SceneError("contact.gamma_n", "only used with contact.damping = \"per_mass\" (it is \"" +
                                            str("contact.damping") + "\")");
}

const toml::node* Scene::get(const std::string& path) const {
  if (!find_key(path)) throw SceneError(path, "not a schema key (program error)");
  const toml::node* n = resolved_.at_path(path).node();
  if (!n) throw SceneError(path, "not used by this scene (custom [[stage]] blocks replace protocol.*)");
  return n;
}

double Scene::num(const std::string& path) const {
  auto n = get(path);
  return n->is_integer() ? double(n->as_integer()->get()) : n->as_floating_point()->get();
}
std::int64_t Scene::integer(const std::string& path) const { return get(path)->as_integer()->get(); }
bool Scene::boolean(const std::string& path) const { return get(path)->as_boolean()->get(); }
std::string Scene::str(const std::string& path) const { return get(path)->as_string()->get(); }
bool Scene::is_set(const std::string& path) const { return user_.at_path(path).node() != nullptr; }

std::size_t Scene::stage_count() const {
  auto arr = resolved_["stage"].as_array();
  return arr ? arr->size() : 0;
}
static const toml::node& stage_node(const toml::table& t, std::size_t i, const std::string& key) {
  return *t["stage"].as_array()->get(i)->as_table()->get(key);
}
double Scene::stage_num(std::size_t i, const std::string& key) const {
  auto& n = stage_node(resolved_, i, key);
  return n.is_integer() ? double(n.as_integer()->get()) : n.as_floating_point()->get();
}
bool Scene::stage_bool(std::size_t i, const std::string& key) const {
  return stage_node(resolved_, i, key).as_boolean()->get();
}
std::string Scene::stage_str(std::size_t i, const std::string& key) const {
  return stage_node(resolved_, i, key).as_string()->get();
}

std::string Scene::resolved_toml() const {
  std::ostringstream o;
  o << "# Resolved scene: every key with its value (defaults filled in).\n";
  toml_table(o, resolved_, "");
  return o.str();
}

std::string Scene::resolve_path(const std::string& p) const {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(dir_) / p).string();
}

}  // namespace chute
