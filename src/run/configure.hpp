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

using LogFn = std::function<void(const std::string&)>;
InitialState prepare_initial_state(const Scene& scene, const ChuteConfig& cfg, int threads,
                                   const LogFn& log);

// The engine that starts from `init` (its grains or state are moved out), on `threads` threads
// with the scene's neighbour settings (gravity: the state's, else straight down).
std::unique_ptr<Engine> make_engine(InitialState& init, const ChuteConfig& cfg, int threads);

std::string default_cache_dir();

}  // namespace chute
