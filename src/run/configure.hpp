#pragma once
// From a validated scene to a ready chute: the configuration object, and the initial grains
// (cached base + flowing grains, or a state file given by initial_state).
#include <functional>
#include <memory>
#include <string>

#include "chute/chute_config.hpp"
#include "engine/engine.hpp"
#include "io/scene.hpp"

namespace chute {

// Scene → configuration, with the time step derived and checked (SceneError on bad values).
ChuteConfig chute_config(const Scene& scene);
// The files a scene names (initial_state) exist and are readable: checked before a run folder
// is made, so a typo fails at once (SceneError).
void check_input_files(const Scene& scene);

struct InitialState {
  Grains grains;          // when built or loaded from a data file
  std::unique_ptr<EngineState> state;  // when continuing from a ChuteLab state file
  double z_base = 0.0;    // base surface height (z = 0 of profiles)
  double theta_deg = 0.0; // the inclination a state file was saved at (its gravity's tilt)
  std::size_t n_base = 0, n_flowing = 0;
  std::string base_source;  // "built", "cache:<file>", or the state file
  double base_build_s = 0.0;
};

// The initial state a scene's initial_state names, read and checked against the scene (box,
// grain diameters): nullptr when the scene names none (the base is poured or cached).
// SceneError naming initial_state when the file is missing, unreadable or does not fit.
std::unique_ptr<InitialState> load_initial_state_file(const Scene& scene, const ChuteConfig& cfg);
// Everything a poured base depends on (kept next to the cached file and compared on reuse).
std::string base_recipe(const ChuteConfig& cfg);
// The file the scene's base is cached in (it may not exist yet).
std::string base_cache_file(const Scene& scene, const ChuteConfig& cfg);

using LogFn = std::function<void(const std::string&)>;
InitialState prepare_initial_state(const Scene& scene, const ChuteConfig& cfg, int threads,
                                   const LogFn& log);

// The engine that starts from `init` (its grains or state are moved out), on `threads` threads
// with the scene's neighbour settings (gravity: the state's, else straight down).
std::unique_ptr<Engine> make_engine(InitialState& init, const ChuteConfig& cfg, int threads);

std::string default_cache_dir();

}  // namespace chute
