#pragma once
// Fidelity of a sweep: the few settings that trade accuracy for cost (stiffness, steps per
// contact, box size, relaxation and averaging times), as named presets — "paper" (the paper's
// values), "fast" (the documented default) and "preview" (pipeline checks only) — that a sweep
// file may adjust field by field. Each field becomes a scene override; docs/sweeps.md says why
// each preset value was chosen.
#include <set>
#include <string>
#include <vector>

namespace chute {

struct Fidelity {
  std::string preset = "fast";  // the preset it started from
  bool adjusted = false;        // a sweep file changed some field of the preset
  double k_n = 0, n_c = 0, lx = 0, ly = 0;                   // mg/d, -, d, d
  double erase_duration = 0, relax_duration = 0, measure_duration = 0;  // sqrt(d/g)
};

// One fidelity field: its name in the sweep file, the scene key it sets, and (for durations)
// the name of the [[stage]] block it sets when the base scene has custom stages.
struct FidelityField {
  const char* name;
  double Fidelity::*member;
  const char* scene_key;
  const char* stage_name;  // nullptr: not a duration
  const char* unit;
  const char* doc;
};
const std::vector<FidelityField>& fidelity_fields();

const std::vector<std::string>& fidelity_preset_names();
// Throws SceneError naming `key` when the preset is unknown (did-you-mean).
Fidelity fidelity_preset(const std::string& name, const std::string& key = "fidelity");

// The fidelity as scene overrides. stage_names lists the base scene's [[stage]] blocks in order
// (empty: the default protocol, set through protocol.*). Throws SceneError when a duration has
// no stage of its name to go to.
std::vector<std::string> fidelity_overrides(const Fidelity& f, const std::vector<std::string>& stage_names);

// One fidelity field (by its name in fidelity_fields()) set to `value`, as scene overrides: its
// scene key, or for a duration in a scene with [[stage]] blocks, the duration of every stage of
// its name. Throws SceneError like fidelity_overrides.
std::vector<std::string> fidelity_field_overrides(const std::string& field, double value,
                                                  const std::vector<std::string>& stage_names);

// One line saying what the fidelity is, for every table and figure ("fast: k_n = k0/100, ...").
// Fields whose scene key the sweep sets itself are shown as "varied" or "set".
std::string fidelity_label(const Fidelity& f, const std::set<std::string>& varied_keys,
                           const std::set<std::string>& fixed_keys);

}  // namespace chute
