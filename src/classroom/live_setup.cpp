#include "classroom/live_setup.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

#include "run/configure.hpp"
#include "run/exit_codes.hpp"
#include "run/observers.hpp"
#include "run/run.hpp"

namespace chute {

namespace {
ParadoxOptions paradox_options(const Scene& scene, double frame_interval) {
  ParadoxOptions p;
  p.regime = regime_params(scene);
  p.blocks = static_cast<int>(scene.integer("profiles.blocks"));
  p.block_frames = std::max<std::int64_t>(1, std::llround(scene.num("profiles.block_time") / frame_interval));
  return p;
}

LayerEstimator layer_estimator(const Scene& scene, const ChuteConfig& cfg) {
  const ProfileOptions po = profile_options(scene, cfg, 1);
  return LayerEstimator(po.sampler, po.est);
}

// The reset: a new engine from the state at the lesson's start, with the scene's parameters,
// its clock, step count and energy tallies carried on (the charts and commands.log stay in order).
EngineReset engine_reset(const Engine& start, const ChuteConfig& cfg, int threads, double theta_deg) {
  auto s0 = std::make_shared<EngineState>(start.state());
  const double z_base = start.z_base();
  return [s0, cfg, threads, theta_deg, z_base](const Engine& now) {
    InitialState init;
    init.state = std::make_unique<EngineState>(*s0);
    init.state->time = now.time();
    init.state->step = now.step();
    init.state->energy = now.energy();
    init.z_base = z_base;
    std::unique_ptr<Engine> e = make_engine(init, cfg, threads);
    e->set_theta(theta_deg);
    return e;
  };
}
}  // namespace

int run_lesson(const LiveArgs& a, const std::function<int(LiveSession&)>& drive) {
  try {
    RunArgs ra;
    ra.scene = a.scene;
    ra.sets = a.sets;
    ra.out = a.out;
    ra.threads = a.threads;
    ra.force = a.force;
    RunOptions ro;
    ro.default_prefix = a.default_prefix;
    ro.scene_observers = false;  // the session measures what it shows
    Run run(ra, ro);             // the session steers the engine itself: no protocol
    Engine& e = run.engine();
    const Scene& scene = run.scene();
    // Start from a flowing state: a short erase stage at the scene's erase angle.
    if (!run.continues_state() && a.settle > 0) {
      e.set_theta(scene.stage_count() == 0 ? scene.num("protocol.erase_theta_deg") : 40.0);
      std::printf("starting the flow (%.1f time units) ...\n", a.settle);
      e.advance(std::llround(a.settle / run.config().model.dt));
    }
    const double theta = scene.num("flow.theta_deg");
    e.set_theta(theta);
    LiveOptions lo;
    lo.dir = run.dir();
    lo.frame_interval = a.frame_interval;
    lo.duration = a.duration;
    lo.replay = a.replay;
    LiveSession session(e, lo, live_frame_renderer(), layer_estimator(scene, run.config()),
                        paradox_options(scene, a.frame_interval), engine_reset(e, run.config(), run.threads(), theta));
    return drive(session);
  } catch (...) {
    return report_failure(std::current_exception());
  }
}

}  // namespace chute
