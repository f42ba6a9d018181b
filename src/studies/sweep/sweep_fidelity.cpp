#include "studies/sweep/sweep_fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "studies/sweep/sweep_names.hpp"
#include "io/scene_error.hpp"

namespace chute {

namespace {

constexpr double kK0 = 5.6e6;  // the paper's stiffness k0, mg/d

struct Preset {
  const char* name;
  Fidelity f;
};

// Why these values: docs/sweeps.md ("Fidelity"). Durations follow the LAMMPS reference runs:
// after a change of θ or μ the flow relaxes over ~150 τ and averages started before ~500 τ
// still drift, so averaging starts at 500–700 τ.
const std::vector<Preset>& presets() {
  static const std::vector<Preset> p = {
      // The paper: k0, dt = t_c/50, the 25.3 d x 20 d base; averaging after 600 τ for 400 τ.
      {"paper", {"paper", false, kK0, 50, 25.3, 20.0, 20.0, 600.0, 400.0}},
      // Default: k0/100 (the stiffest that costs minutes, not hours), a quarter of the base
      // area (same averages within 0.2 % at μ = 0.5), averaging after 500 τ for 200 τ.
      {"fast", {"fast", false, kK0 / 100, 50, 12.65, 10.0, 20.0, 500.0, 200.0}},
      // Pipeline checks only: too short to be steady; never for conclusions.
      {"preview", {"preview", false, kK0 / 100, 50, 12.65, 10.0, 10.0, 150.0, 50.0}},
  };
  return p;
}

std::string num(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

// "k0/100" where k_n is k0 over a power of ten, else the number.
std::string stiffness_text(double k) {
  const double ratio = kK0 / k;
  const double r = std::round(ratio);
  if (std::abs(ratio - r) < 1e-9 * ratio && r >= 1) return r == 1 ? "k0" : "k0/" + num(r);
  return num(k);
}

}  // namespace

const std::vector<FidelityField>& fidelity_fields() {
  static const std::vector<FidelityField> f = {
      {"k_n", &Fidelity::k_n, "contact.k_n", nullptr, "mg/d", "normal stiffness (k0 = 5.6e6)"},
      {"n_c", &Fidelity::n_c, "time.n_c", nullptr, "", "steps per contact time (dt = t_c / n_c)"},
      {"lx", &Fidelity::lx, "box.lx", nullptr, "d", "box length along the flow"},
      {"ly", &Fidelity::ly, "box.ly", nullptr, "d", "box width"},
      {"erase_duration", &Fidelity::erase_duration, "protocol.erase_duration", "erase", "sqrt(d/g)",
       "time at the erase angle"},
      {"relax_duration", &Fidelity::relax_duration, "protocol.relax_duration", "relax", "sqrt(d/g)",
       "time at θ before averaging"},
      {"measure_duration", &Fidelity::measure_duration, "protocol.measure_duration", "measure",
       "sqrt(d/g)", "averaging time"},
  };
  return f;
}

const std::vector<std::string>& fidelity_preset_names() {
  static const std::vector<std::string> n = [] {
    std::vector<std::string> v;
    for (auto& p : presets()) v.push_back(p.name);
    return v;
  }();
  return n;
}

Fidelity fidelity_preset(const std::string& name, const std::string& key) {
  for (auto& p : presets())
    if (name == p.name) return p.f;
  std::string list;
  for (auto& n : fidelity_preset_names()) list += " \"" + n + "\"";
  const std::string near = nearest_word(name, fidelity_preset_names());
  throw SceneError(key, "unknown fidelity preset \"" + name + "\"" +
                            (near.empty() ? "" : " (did you mean \"" + near + "\"?)") + "; allowed: one of" + list);
}

namespace {
std::vector<std::string> field_overrides(const FidelityField& fld, double v, const std::vector<std::string>& stage_names) {
  const std::string value = num(v);
  if (!fld.stage_name || stage_names.empty()) return {std::string(fld.scene_key) + "=" + value};
  std::vector<std::string> out;
  for (std::size_t i = 0; i < stage_names.size(); ++i)
    if (stage_names[i] == fld.stage_name) out.push_back("stage[" + std::to_string(i) + "].duration=" + value);
  if (out.empty())
    throw SceneError(std::string("fidelity.") + fld.name,
                     std::string("the base scene has [[stage]] blocks but none named \"") + fld.stage_name +
                         "\" to take this duration; name the stage so or use the default protocol");
  return out;
}
}  // namespace

std::vector<std::string> fidelity_field_overrides(const std::string& field, double value,
                                                  const std::vector<std::string>& stage_names) {
  for (const auto& fld : fidelity_fields())
    if (field == fld.name) return field_overrides(fld, value, stage_names);
  throw SceneError("fidelity." + field, "unknown fidelity field");
}

std::vector<std::string> fidelity_overrides(const Fidelity& f, const std::vector<std::string>& stage_names) {
  std::vector<std::string> out;
  for (const auto& fld : fidelity_fields()) {
    auto o = field_overrides(fld, f.*fld.member, stage_names);
    out.insert(out.end(), o.begin(), o.end());
  }
  return out;
}

std::string fidelity_label(const Fidelity& f, const std::set<std::string>& varied_keys,
                           const std::set<std::string>& fixed_keys) {
  auto shown = [&](const char* scene_key, const std::string& text) {
    if (varied_keys.count(scene_key)) return std::string("varied");
    if (fixed_keys.count(scene_key)) return std::string("set by the sweep");
    return text;
  };
  std::ostringstream o;
  o << f.preset << (f.adjusted ? " (adjusted)" : "") << ": k_n " << shown("contact.k_n", stiffness_text(f.k_n))
    << ", n_c " << shown("time.n_c", num(f.n_c));
  const bool box_own = !varied_keys.count("box.lx") && !varied_keys.count("box.ly") &&
                       !fixed_keys.count("box.lx") && !fixed_keys.count("box.ly");
  o << ", box " << (box_own ? num(f.lx) + " x " + num(f.ly) + " d" : std::string("set by the sweep"));
  o << ", relax " << shown("protocol.relax_duration", num(f.relax_duration)) << ", average "
    << shown("protocol.measure_duration", num(f.measure_duration)) << " sqrt(d/g)";
  return o.str();
}

}  // namespace chute
