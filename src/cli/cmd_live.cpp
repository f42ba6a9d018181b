// Subcommand live: a continuously running flow that a teacher steers from the keyboard.
#include <cstdio>
#include <memory>

#include <cmath>

#include "classroom/live_session.hpp"
#include "cli/commands.hpp"
#include "run/exit_codes.hpp"
#include "run/run.hpp"

namespace chute {

FrameRenderer live_frame_renderer();  // render/ supplies it (classroom/live_render.cpp)

namespace {
struct LiveArgs {
  std::string scene, out, replay;
  std::vector<std::string> sets;
  double frame_interval = 1.0, duration = 0.0, settle = 5.0;
  int threads = 0;
  bool force = false;
};

int run_live(const LiveArgs& a) {
  try {
    RunArgs ra;
    ra.scene = a.scene;
    ra.sets = a.sets;
    ra.out = a.out;
    ra.threads = a.threads;
    ra.force = a.force;
    RunOptions ro;
    ro.default_prefix = "runs/live-";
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
    e.set_theta(scene.num("flow.theta_deg"));
    LiveOptions lo;
    lo.dir = run.dir();
    lo.frame_interval = a.frame_interval;
    lo.duration = a.duration;
    lo.replay = a.replay;
    LiveSession session(e, lo, live_frame_renderer());
    return session.run();
  } catch (...) {
    return report_failure(std::current_exception());
  }
}
}  // namespace

void add_live_command(CLI::App& app) {
  auto a = std::make_shared<LiveArgs>();
  auto* c = app.add_subcommand("live", "Run a flow continuously, steered from standard input (set mu 0.8, quit, ...)");
  c->add_option("scene", a->scene, "Scene file (TOML)")->required()->check(CLI::ExistingFile);
  c->add_option("--out,-o", a->out, "Folder for live.png, live.json, live.html, commands.log");
  c->add_option("--set,-s", a->sets, "Override a scene key: key=value");
  c->add_option("--frame-interval", a->frame_interval, "Simulated time between frames")->check(CLI::PositiveNumber);
  c->add_option("--duration", a->duration, "Stop after this simulated time (default: until quit)")->check(CLI::NonNegativeNumber);
  c->add_option("--settle", a->settle, "Simulated time at the erase angle before going live")->check(CLI::NonNegativeNumber);
  c->add_option("--replay", a->replay, "Replay a commands.log of an earlier lesson")->check(CLI::ExistingFile);
  c->add_option("--threads,-j", a->threads, "OpenMP threads (default: all cores)");
  c->add_flag("--force", a->force, "Reuse an existing folder");
  c->callback([a] { std::exit(run_live(*a)); });
}

}  // namespace chute
