#include "studies/sweep/sweep_toml.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "studies/sweep/sweep_names.hpp"
#include "studies/sweep/sweep_spec.hpp"
#include "io/scene_schema.hpp"

namespace chute::sweep_toml {

namespace {

std::vector<std::string> keys_under(const std::string& prefix) {
  std::vector<std::string> out;
  for (auto& k : sweep_keys())
    if (k.path.rfind(prefix, 0) == 0 && k.path.find('.', prefix.size()) == std::string::npos)
      out.push_back(k.path.substr(prefix.size()));
  return out;
}

}  // namespace

// Every key of table t must be one of the sweep keys under prefix ("" top level, "vary[]." ...).
void check_known(const toml::table& t, const std::string& prefix, const std::string& shown_prefix) {
  const auto allowed = keys_under(prefix);
  for (auto&& [k, n] : t) {
    const std::string key(k.str());
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string near = nearest_word(key, allowed);
    throw SceneError(shown_prefix + key, "unknown sweep key" +
                                             (near.empty() ? std::string() : " (did you mean '" + shown_prefix + near + "'?)") +
                                             "; docs/sweeps.md lists every key");
  }
}

// A scalar as TOML text; floats in their shortest exact form (0.7, not 0.69999999999999996).
std::string node_text(const toml::node& n) {
  if (n.is_floating_point() && std::isfinite(n.as_floating_point()->get()))
    return nlohmann::json(n.as_floating_point()->get()).dump();
  std::ostringstream o;
  n.visit([&](auto&& v) { o << v; });
  return o.str();
}

bool is_scalar(const toml::node& n) { return !n.is_table() && !n.is_array(); }

bool is_number_text(const std::string& v) {
  try {
    std::size_t used = 0;
    std::stod(v, &used);
    return used == v.size();
  } catch (const std::exception&) {
    return false;
  }
}

std::string need_string(const toml::node& n, const std::string& key) {
  if (!n.is_string()) throw SceneError(key, "value " + node_text(n) + " is not a string");
  return n.as_string()->get();
}

double need_number(const toml::node& n, const std::string& key) {
  if (!n.is_number()) throw SceneError(key, "value " + node_text(n) + " is not a number");
  const double v = n.is_integer() ? double(n.as_integer()->get()) : n.as_floating_point()->get();
  if (!std::isfinite(v)) throw SceneError(key, "value " + node_text(n) + " is not finite");
  return v;
}

// A scene key as a sweep may set it: a schema key, or stage[N].<stage key>.
void check_scene_key(const std::string& key, const std::string& shown) {
  if (key.rfind("stage[", 0) == 0) {
    const auto close = key.find("].");
    const std::string idx = close == std::string::npos ? "" : key.substr(6, close - 6);
    const bool digits = !idx.empty() && std::all_of(idx.begin(), idx.end(), ::isdigit);
    if (digits && find_key("stage[]." + key.substr(close + 2))) return;
    throw SceneError(shown, "is not a stage key: expected stage[N].KEY with KEY one of the stage[] keys of `chutelab keys`");
  }
  if (find_key(key) && key.rfind("stage[]", 0) != 0) return;
  const std::string near = nearest_key(key);
  throw SceneError(shown, "unknown scene key" + (near.empty() ? std::string() : " (did you mean '" + near + "'?)") +
                              "; `chutelab keys` lists every key");
}

// [set] with nested tables flattened to dotted scene keys.
void flatten_set(const toml::table& t, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out) {
  for (auto&& [k, n] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (n.is_table() && !find_key(key)) {
      flatten_set(*n.as_table(), key, out);
      continue;
    }
    check_scene_key(key, "set." + key);
    if (!is_scalar(n)) throw SceneError("set." + key, "must be a single value (a number, string or boolean)");
    out.emplace_back(key, node_text(n));
  }
}

std::string fmt_number(double v) {
  std::ostringstream o;
  o.precision(12);
  o << v;
  std::string s = o.str();
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // a float, as TOML text
  return s;
}


}  // namespace chute::sweep_toml
