#pragma once
// The shared steady flow (measure_runs.hpp) as an engine to steer: the live mode's, the
// lesson server's and the panel lesson's tests continue it from its final state.
#include <memory>

#include "chute/incline.hpp"
#include "measure_runs.hpp"
#include "run/configure.hpp"
#include "run/observers.hpp"

namespace chute::testing {

struct SteadyFlow {
  Scene scene;
  ChuteConfig cfg;
  std::unique_ptr<Engine> engine;
  double z_base = 0.0;
  ProfileOptions po;
  // The engine's view at θ = 28° on its base, in a measuring stage.
  Snapshot measuring() const { return Snapshot{engine->view(), 28.0, z_base, "measure", true}; }
};

// The shared steady flow at θ = 28°, continued from its final state (no engine when the run failed).
inline SteadyFlow steady_flow() {
  SteadyFlow f;
  const std::string run = steady_flow_run();
  if (run.empty()) return f;
  f.scene = Scene::from_file(run + "/scene.toml", {"initial_state=\"" + run + "/final_state.h5\""});
  f.cfg = chute_config(f.scene);
  InitialState init = prepare_initial_state(f.scene, f.cfg, 1, [](const std::string&) {});
  f.engine = make_engine(init, f.cfg, 1);
  tilt(*f.engine, 28.0);
  f.z_base = init.z_base;
  f.po = profile_options(f.scene, f.cfg, 1);
  return f;
}

}  // namespace chute::testing
