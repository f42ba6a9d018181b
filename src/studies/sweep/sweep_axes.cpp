#include "studies/sweep/sweep_axes.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "studies/sweep/sweep_names.hpp"
#include "studies/sweep/sweep_toml.hpp"
#include "io/scene_error.hpp"

namespace chute {

using namespace sweep_toml;

namespace {

constexpr std::size_t kMaxRangeSteps = 10000;  // a range longer than this is a typo

// The value list of an axis key: an array of scalars, or {from, to, step}.
// unique: no value twice (a zip's lists may repeat values; its tuples may not, see parse_axis).
std::vector<std::string> axis_values(const toml::node& n, const std::string& shown, bool unique = true) {
  std::vector<std::string> out;
  if (auto arr = n.as_array()) {
    if (arr->empty()) throw SceneError(shown, "is an empty list; give at least one value");
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::node& v = *arr->get(i);
      if (!is_scalar(v))
        throw SceneError(shown + "[" + std::to_string(i) + "]", "must be a single value (a number, string or boolean)");
      out.push_back(node_text(v));
    }
  } else if (auto rt = n.as_table()) {
    check_known(*rt, "vary[].range.", shown + ".");
    for (const char* k : {"from", "to", "step"})
      if (!rt->contains(k)) throw SceneError(shown + "." + k, "is missing; a range is {from, to, step}");
    const double from = need_number(*rt->get("from"), shown + ".from");
    const double to = need_number(*rt->get("to"), shown + ".to");
    const double step = need_number(*rt->get("step"), shown + ".step");
    if (!(step > 0)) throw SceneError(shown + ".step", "value " + fmt_number(step) + " must be positive");
    if (to < from)
      throw SceneError(shown + ".to", "value " + fmt_number(to) + " is below from = " + fmt_number(from));
    const double count = std::floor((to - from) / step + 1e-9) + 1;
    if (count > double(kMaxRangeSteps))
      throw SceneError(shown + ".step", "gives " + fmt_number(count) + " values; at most " + std::to_string(kMaxRangeSteps));
    for (std::size_t i = 0; i < std::size_t(count); ++i) out.push_back(fmt_number(from + double(i) * step));
  } else {
    throw SceneError(shown, "must be a list of values or a range {from = ..., to = ..., step = ...}");
  }
  for (std::size_t i = 0; unique && i < out.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (plain_value(out[i]) == plain_value(out[j]))
        throw SceneError(shown, "value " + plain_value(out[i]) + " appears twice");
  return out;
}

// chain = true (optionally start = one of the values): a continuation chain (sweep_chain.hpp).
void parse_chain(const toml::table& t, const std::string& at, SweepAxis& a) {
  if (t.contains("chain")) {
    auto b = t["chain"].as_boolean();
    if (!b) throw SceneError(at + ".chain", "value " + node_text(*t.get("chain")) + " is not a boolean; allowed: true or false");
    a.chain = b->get();
  }
  if (!t.contains("start")) return;
  if (!a.chain) throw SceneError(at + ".start", "only a chain has a start; add chain = true");
  const double v = need_number(*t.get("start"), at + ".start");
  for (std::size_t i = 0; i < a.values.size(); ++i)
    if (std::stod(a.values[i].front()) == v) {
      a.chain_start = long(i);
      return;
    }
  throw SceneError(at + ".start", "value " + plain_value(node_text(*t.get("start"))) + " is not one of the axis' values");
}

}  // namespace

// [bisect] (sweep_bisect.hpp): the keys that hold the angle, the range and the final width.
BisectSpec parse_bisect(const toml::node* n) {
  BisectSpec b;
  if (!n) return b;
  auto t = n->as_table();
  if (!t) throw SceneError("bisect", "must be a table: [bisect] keys = [...], from, to, width");
  check_known(*t, "bisect.", "bisect.");
  b.enabled = true;
  auto arr = (*t)["keys"].as_array();
  if (!arr || arr->empty()) throw SceneError("bisect.keys", "must be a list of the scene keys that hold the angle");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const std::string shown = "bisect.keys[" + std::to_string(i) + "]";
    b.keys.push_back(need_string(*arr->get(i), shown));
    check_scene_key(b.keys.back(), shown + " = \"" + b.keys.back() + "\"");
  }
  if (t->contains("name")) b.name = need_string(*t->get("name"), "bisect.name");
  if (!is_folder_safe(b.name)) throw SceneError("bisect.name", "value \"" + b.name + "\" must use only letters, digits and . _ + -");
  if (t->contains("from")) b.from = need_number(*t->get("from"), "bisect.from");
  if (t->contains("to")) b.to = need_number(*t->get("to"), "bisect.to");
  if (t->contains("width")) b.width = need_number(*t->get("width"), "bisect.width");
  if (!(b.from > b.to)) throw SceneError("bisect.from", "value " + fmt_number(b.from) + " must be above bisect.to = " + fmt_number(b.to));
  if (!(b.width > 0)) throw SceneError("bisect.width", "value " + fmt_number(b.width) + " must be positive");
  return b;
}

SweepAxis parse_axis(const toml::table& t, std::size_t idx) {
  const std::string at = "vary[" + std::to_string(idx) + "]";
  check_known(t, "vary[].", at + ".");
  SweepAxis a;
  const int forms = int(t.contains("key")) + int(t.contains("keys")) + int(t.contains("zip"));
  if (forms != 1) throw SceneError(at, "give exactly one of key, keys or zip");
  if (t.contains("zip")) {
    if (t.contains("values") || t.contains("range"))
      throw SceneError(at + ".zip", "a zip carries its own lists; remove values/range");
    auto z = t["zip"].as_table();
    if (!z || z->empty()) throw SceneError(at + ".zip", "must be a table of key = [values] (at least one key)");
    std::vector<std::vector<std::string>> cols;
    for (auto&& [k, n] : *z) {
      const std::string key(k.str());
      check_scene_key(key, at + ".zip." + key);
      a.keys.push_back(key);
      cols.push_back(axis_values(n, at + ".zip." + key, false));
      if (cols.back().size() != cols.front().size())
        throw SceneError(at + ".zip." + key, "has " + std::to_string(cols.back().size()) + " values but " +
                                                 a.keys.front() + " has " + std::to_string(cols.front().size()) +
                                                 "; zipped lists must have the same length");
    }
    for (std::size_t i = 0; i < cols.front().size(); ++i) {
      a.values.emplace_back();
      for (auto& c : cols) a.values.back().push_back(c[i]);
    }
    // A key's list may repeat a value; two steps equal in every key may not.
    auto same = [&](std::size_t i, std::size_t j) {
      for (auto& c : cols)
        if (plain_value(c[i]) != plain_value(c[j])) return false;
      return true;
    };
    for (std::size_t i = 0; i < a.values.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (same(i, j))
          throw SceneError(at + ".zip", "steps " + std::to_string(j) + " and " + std::to_string(i) +
                                            " have the same value in every key");
  } else {
    if (t.contains("key")) {
      a.keys.push_back(need_string(*t.get("key"), at + ".key"));
    } else {
      auto arr = t["keys"].as_array();
      if (!arr || arr->empty()) throw SceneError(at + ".keys", "must be a list of scene keys");
      for (std::size_t i = 0; i < arr->size(); ++i)
        a.keys.push_back(need_string(*arr->get(i), at + ".keys[" + std::to_string(i) + "]"));
    }
    for (auto& k : a.keys) check_scene_key(k, at + (t.contains("key") ? ".key" : ".keys") + " = \"" + k + "\"");
    if (int(t.contains("values")) + int(t.contains("range")) != 1)
      throw SceneError(at, "give exactly one of values = [...] or range = {from, to, step}");
    const std::string which = t.contains("values") ? "values" : "range";
    for (auto& v : axis_values(*t.get(which), at + "." + which)) a.values.push_back(std::vector<std::string>(a.keys.size(), v));
  }
  if (t.contains("chain") && t["chain"].value_or(false))
    for (auto& v : a.values)
      if (!is_number_text(v.front()))
        throw SceneError(at + ".chain", "a chain orders its values, so they must be numbers; " + plain_value(v.front()) + " is not");
  a.name = t.contains("name") ? need_string(*t.get("name"), at + ".name") : short_key_name(a.keys.front());
  if (!a.name.empty() && !is_folder_safe(a.name))
    throw SceneError(at + ".name", "value \"" + a.name + "\" must use only letters, digits and . _ + -");
  if (auto lab = t["labels"].as_array()) {
    if (lab->size() != a.size())
      throw SceneError(at + ".labels", "has " + std::to_string(lab->size()) + " labels for " + std::to_string(a.size()) + " values");
    for (std::size_t i = 0; i < lab->size(); ++i) a.labels.push_back(need_string(*lab->get(i), at + ".labels[" + std::to_string(i) + "]"));
  } else if (t.contains("labels")) {
    throw SceneError(at + ".labels", "must be a list of strings, one per value");
  } else {
    for (auto& v : a.values) a.labels.push_back(plain_value(v.front()));
  }
  for (std::size_t i = 0; i < a.labels.size(); ++i)
    if (!is_folder_safe(a.labels[i]))
      throw SceneError(at + (t.contains("labels") ? ".labels[" + std::to_string(i) + "]" : ""),
                       "\"" + a.labels[i] + "\" cannot be part of a folder name (letters, digits and . _ + - only); give labels = [...]");
  parse_chain(t, at, a);
  return a;
}


}  // namespace chute
