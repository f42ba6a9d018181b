#pragma once
// A sweep file: a base scene, the fidelity it runs at, fixed overrides and the parameters to
// vary, checked as strictly as a scene (unknown keys with did-you-mean, types, ranges →
// SceneError, exit code 2) and expanded into points, each a list of `key=value` overrides of
// the base scene. Format: docs/sweeps.md.
#include <string>
#include <utility>
#include <vector>

#include "studies/sweep/sweep_fidelity.hpp"
#include "io/scene_error.hpp"

namespace chute {

// Which figure a sweep makes (drives the plots and the derived tables).
enum class SweepFigure { None, Profiles, PhaseDiagram, MuEffect };
const char* to_string(SweepFigure f);

// One axis of the sweep: one key, several keys set to the same value ("keys"), or several
// keys whose lists advance together ("zip"). Axes combine as a product.
struct SweepAxis {
  std::string name;                             // short name in point folder names ("theta")
  std::vector<std::string> keys;                // scene keys this axis sets
  std::vector<std::vector<std::string>> values;  // values[i][k]: TOML text of key k at step i
  std::vector<std::string> labels;              // labels[i]: text of step i in folder names
  bool chain = false;                           // a continuation chain (sweep_chain.hpp)
  long chain_start = -1;                        // index of its start value (-1: the largest)
  std::size_t size() const { return values.size(); }
};

struct SweepPoint {
  std::string name;                 // folder name under the sweep folder ("H20_theta24")
  std::vector<std::string> sets;    // every override, applied in order: fidelity, set, vary
  std::vector<std::pair<std::string, std::string>> varied;  // (key, value text) from the axes
  std::vector<std::size_t> axis_index;  // index of its value on each axis
  long parent = -1;                     // chains: the point whose final state it starts from
};

// What the overlay plots show (see docs/sweeps.md): the x axis of the depth-average panels,
// the parameter that separates series, and which points the profile overlays show.
struct PlotSpec {
  std::string x, series;                                    // vary keys ("" = none)
  std::vector<std::pair<std::string, std::string>> select;  // (vary key, value text)
};

// [bisect]: θ_stop brackets instead of a grid of angles (sweep_bisect.hpp).
struct BisectSpec {
  bool enabled = false;
  std::vector<std::string> keys;  // scene keys set to the angle (the θ of every stage that has one)
  std::string name = "theta";     // in point names: <vary point>_<name><angle>
  double from = 30.0;             // the steepest angle: where the flow must be running
  double to = 16.0;               // the lowest angle considered
  double width = 0.5;             // the bracket's final width (θ_stop to ± width / 2)
};

struct SweepSpec {
  std::string path;          // the sweep file
  std::string name, description;
  std::string base_scene;    // absolute path of the base scene
  SweepFigure figure = SweepFigure::None;
  Fidelity fidelity;
  std::vector<std::string> fixed;  // [set] as key=value
  std::vector<SweepAxis> axes;
  PlotSpec plot;
  BisectSpec bisect;
  std::vector<SweepPoint> points;
  std::vector<std::string> stage_names;           // the base scene's [[stage]] names (empty: protocol.*)
  std::vector<std::vector<std::size_t>> chains;   // point indices in run order (sweep_chain.hpp)
  // Per chain, the position where its branch above the start begins (0: no such branch). That
  // branch starts from the start point only, so locally it runs beside the branch below it.
  std::vector<std::size_t> chain_forks;

  // Reads, validates and expands a sweep file. fidelity_preset (from --fidelity) replaces the
  // file's fidelity when not empty. Throws SceneError (key named, exit code 2).
  static SweepSpec from_file(const std::string& path, const std::string& fidelity_preset = "");
  static SweepSpec from_string(const std::string& text, const std::string& dir,
                               const std::string& name, const std::string& fidelity_preset = "");

  bool is_varied(const std::string& key) const;
  // What every table and figure of this sweep says about its fidelity.
  std::string fidelity_text() const;
};

// Every key a sweep file may hold, with its meaning (for did-you-mean and docs/sweeps.md).
struct SweepKey {
  std::string path, type, doc;
};
const std::vector<SweepKey>& sweep_keys();

// Formats a scalar value text for a table cell or folder name: 24.0 → "24", 'x' → "x".
std::string plain_value(const std::string& toml_text);

}  // namespace chute
