#pragma once
// A validated scene: the user's TOML checked against the schema (unknown keys, types, ranges,
// contradictions), with every default filled in. Modules read their own keys from it.
#include <cstdint>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "io/scene_error.hpp"

namespace chute {

class Scene {
 public:
  // overrides are "key=value" strings (--set); value is TOML (bare words are strings).
  static Scene from_file(const std::string& path, const std::vector<std::string>& overrides = {});
  static Scene from_string(const std::string& text, const std::vector<std::string>& overrides = {},
                           const std::string& name = "scene");
  // A scene's own resolved_toml() (a run folder's scene.toml, a checkpoint's scene): every key
  // is present, so the "both given" rules, which a resolution already passed, do not apply.
  static Scene from_resolved(const std::string& text);

  double num(const std::string& path) const;
  std::int64_t integer(const std::string& path) const;
  bool boolean(const std::string& path) const;
  std::string str(const std::string& path) const;
  bool is_set(const std::string& path) const;  // given by the user (file or --set)

  // Custom [[stage]] items (empty when the default protocol applies).
  std::size_t stage_count() const;
  double stage_num(std::size_t i, const std::string& key) const;
  bool stage_bool(std::size_t i, const std::string& key) const;
  std::string stage_str(std::size_t i, const std::string& key) const;

  std::string resolved_toml() const;  // every key, defaults filled in
  const std::string& name() const { return name_; }
  const std::string& source_dir() const { return dir_; }  // relative paths resolve here
  std::string resolve_path(const std::string& p) const;

  // Applies one "key=value" to a table (used for --set and by sweeps).
  static void apply_override(toml::table& t, const std::string& kv);

 private:
  void validate_and_resolve();
  bool resolved_input_ = false;
  const toml::node* get(const std::string& path) const;

  toml::table user_, resolved_;
  std::string name_, dir_;
};

// Levenshtein-nearest schema key, for "did you mean" messages ("" if nothing is close).
std::string nearest_key(const std::string& path);
// Levenshtein distance: the "did you mean" of scene, sweep and demo keys.
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace chute
