#include "classroom/live_setup.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "chute/incline.hpp"
#include "classroom/demo_file.hpp"
#include "io/run_folder.hpp"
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
// (The session goes back to the lesson's inclination with it: LiveOptions::theta_deg.)
EngineReset engine_reset(const Engine& start, const ChuteConfig& cfg, int threads, double theta_deg) {
  auto s0 = std::make_shared<EngineState>(start.state());
  return [s0, cfg, threads, theta_deg](const Engine& now) {
    InitialState init;
    init.state = std::make_unique<EngineState>(*s0);
    init.state->time = now.time();
    init.state->step = now.step();
    init.state->energy = now.energy();
    std::unique_ptr<Engine> e = make_engine(init, cfg, threads);
    tilt(*e, theta_deg);
    return e;
  };
}
}  // namespace

namespace {
RunArgs run_args(const LiveArgs& a) {
  RunArgs ra;
  ra.scene = a.scene;
  ra.sets = a.sets;
  ra.out = a.out;
  ra.threads = a.threads;
  ra.force = a.force;
  return ra;
}

RunOptions lesson_run_options(const LiveArgs& a) {
  RunOptions ro;
  ro.default_prefix = a.default_prefix;
  ro.scene_observers = false;  // the session measures what it shows
  return ro;
}

// The Run's engine settled into a flow, and the session on it (the session steers the engine
// itself: no protocol).
std::unique_ptr<LiveSession> lesson_session(Run& run, const LiveArgs& a, LiveOptions lo, FrameRenderer render) {
  Engine& e = run.engine();
  const Scene& scene = run.scene();
  // Start from a flowing state: a short erase stage at the scene's erase angle.
  if (!run.continues_state() && a.settle > 0) {
    tilt(e, scene.stage_count() == 0 ? scene.num("protocol.erase_theta_deg") : 40.0);
    std::printf("starting the flow%s%s (%.1f time units) ...\n", lo.name.empty() ? "" : " of ", lo.name.c_str(), a.settle);
    e.advance(std::llround(a.settle / run.config().model.dt));
  }
  const double theta = scene.num("flow.theta_deg");
  tilt(e, theta);
  lo.theta_deg = theta;
  lo.z_base = run.record().z_base;
  lo.dir = run.dir();
  lo.frame_interval = a.frame_interval;
  lo.duration = a.duration;
  return std::make_unique<LiveSession>(e, lo, std::move(render), layer_estimator(scene, run.config()),
                                       paradox_options(scene, a.frame_interval),
                                       engine_reset(e, run.config(), run.threads(), theta));
}

std::string mu_text(double mu) {
  std::ostringstream o;
  o << mu;
  return o.str();
}
}  // namespace

int run_lesson(const LiveArgs& a, const std::function<int(LiveSession&)>& drive) {
  try {
    Run run(run_args(a), lesson_run_options(a));
    LiveOptions lo;
    lo.replay = a.replay;
    std::unique_ptr<LiveSession> session = lesson_session(run, a, lo, live_frame_renderer(1280, 960));
    return drive(*session);
  } catch (...) {
    return report_failure(std::current_exception());
  }
}

int run_panel_lesson(const LiveArgs& a, const std::vector<double>& mu, const std::function<int(PanelLesson&)>& drive) {
  try {
    if (mu.empty()) throw SceneError("--panel-mu", "--panels needs at least one μ (e.g. --panel-mu 0.3,0.5)");
    const Scene scene = Scene::from_file(a.scene, a.sets);  // bad keys: exit 2 before any folder
    const std::string dir = a.out.empty() ? a.default_prefix + scene.name() + "-panels" : a.out;
    prepare_run_folder(dir, a.force);
    const int threads = resolve_threads(a.threads);
    const int per_panel = std::max(1, threads / int(mu.size()));
    std::vector<std::unique_ptr<Run>> runs;
    std::vector<std::unique_ptr<LiveSession>> panels;
    for (std::size_t k = 0; k < mu.size(); ++k) {
      LiveArgs pa = a;
      pa.sets.push_back("contact.mu=" + mu_text(mu[k]));
      pa.out = dir + "/" + mu_label(mu[k]);
      pa.threads = per_panel;
      runs.push_back(std::make_unique<Run>(run_args(pa), lesson_run_options(pa)));
      LiveOptions lo;
      lo.read_stdin = false;  // the lesson reads it
      lo.static_page = false;
      lo.name = "panel " + std::to_string(k + 1) + " (mu = " + mu_text(mu[k]) + ")";
      panels.push_back(lesson_session(*runs.back(), pa, lo, live_frame_renderer(640, 480)));
    }
    PanelOptions po;
    po.dir = dir;
    po.frame_interval = a.frame_interval;
    po.duration = a.duration;
    po.replay = a.replay;
    po.workers = std::min(threads, int(mu.size()));
    PanelLesson lesson(std::move(panels), po);
    return drive(lesson);
  } catch (...) {
    return report_failure(std::current_exception());
  }
}

}  // namespace chute
