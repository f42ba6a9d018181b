#pragma once
// The demo file (scenes/demo/mu_paradox.toml): an ordinary scene (every key of `chutelab keys`)
// plus one [demo] table saying which μ values to run side by side and how to show them. The
// [demo] keys are validated like scene keys (unknown key with did-you-mean, type, range,
// contradictions → SceneError naming key, value and allowed range; exit code 2); the scene
// part is validated by Scene for every μ before anything runs. Keys: docs/demo.md.
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "io/scene_error.hpp"

namespace chute {

struct DemoOverride {
  double mu = 0;
  std::vector<std::string> sets;  // scene "key=value" for this μ only
};

struct DemoSpec {
  std::string path;                 // the demo file
  std::string title;                // shown above the summary
  std::vector<double> mu;           // one panel per value, in the file's order
  std::vector<DemoOverride> overrides;
  int parallel = 2;                 // runs at a time
  int threads_per_run = 1;          // OpenMP threads of each run
  int frames = 200;                 // movie frames, ending with the shortest run
  double frame_interval = 0.2;      // simulated time between movie frames
  int fps = 25;                     // movie frames per second
  bool cutaway = false;             // pictures show the back half only (the mid-plane)
  std::string color = "sliding";    // colouring of the pictures
  int panel_width = 480, panel_height = 360;  // pixels of one panel
  std::string scene_toml;           // the scene part of the file (relative paths made absolute)

  // The scene overrides of one μ: contact.mu, then that μ's [[demo.override]] sets.
  std::vector<std::string> sets_for(double mu) const;
};

// The [demo] keys with their type, default, range and meaning (for errors and docs/demo.md).
struct DemoKeyDoc {
  std::string key, type, def, range, doc;
};
const std::vector<DemoKeyDoc>& demo_keys();

DemoSpec read_demo_file(const std::string& path);
DemoSpec parse_demo(const std::string& text, const std::string& source_dir, const std::string& name);

// "0.3" -> "mu_0.3": the run folder of one μ inside the demo folder.
std::string mu_label(double mu);

}  // namespace chute
