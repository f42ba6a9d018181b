#pragma once
// Reading a sweep file's TOML (docs/sweeps.md): the checks and conversions its parts share. Each
// throws SceneError naming the key as the file spells it and the value, with what is allowed.
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

namespace chute::sweep_toml {

// Every key of table t must be one of the sweep keys under prefix ("" top level, "vary[]." ...).
void check_known(const toml::table& t, const std::string& prefix, const std::string& shown_prefix);
// A scalar as TOML text; floats in their shortest exact form (0.7, not 0.69999999999999996).
std::string node_text(const toml::node& n);
bool is_scalar(const toml::node& n);
bool is_number_text(const std::string& v);
std::string need_string(const toml::node& n, const std::string& key);
double need_number(const toml::node& n, const std::string& key);  // finite
// A scene key as a sweep may set it: a schema key, or stage[N].<stage key>.
void check_scene_key(const std::string& key, const std::string& shown);
// [set] with nested tables flattened to dotted scene keys.
void flatten_set(const toml::table& t, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out);
std::string fmt_number(double v);  // as TOML float text (a ".0" added to integers)

}  // namespace chute::sweep_toml
