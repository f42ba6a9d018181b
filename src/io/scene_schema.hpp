#pragma once
// Every scene key: its type, default, unit, allowed range and meaning. The parser, the
// validator, `chutelab keys` and docs/scenes.md all read this one table.
#include <string>
#include <vector>

namespace chute {

enum class KeyType { Number, Integer, Bool, String };

struct KeySpec {
  std::string path;         // "contact.k_n"; items of [[stage]] are "stage[].theta_deg"
  KeyType type;
  std::string def;          // default, as TOML text ("" = none / empty string)
  double min = 0, max = 0;  // allowed closed range (numbers and integers)
  std::string unit;
  std::string doc;
  std::vector<std::string> choices = {};  // for strings with a fixed set of values (= {}: rows may leave it out)
  bool min_open = false;             // range excludes min itself
};

const std::vector<KeySpec>& scene_schema();
const KeySpec* find_key(const std::string& path);
std::string type_name(KeyType t);

}  // namespace chute
