// Subcommand serve: the live flow on a web page for the classroom (docs/demo.md, "A lesson").
#include <csignal>
#include <cstdio>
#include <functional>
#include <memory>
#include <vector>

#include "cli/commands.hpp"
#include "classroom/demo_driver.hpp"
#include "cli/options.hpp"
#include "classroom/lesson_server.hpp"
#include "classroom/live_setup.hpp"
#include "run/exit_codes.hpp"
#include "run/install_paths.hpp"

namespace chute {

namespace {
struct ServeArgs {
  LiveArgs live;
  ServeOptions http;
  bool panels = false;
  std::vector<double> panel_mu;  // "" = the demo file's μ
};

// Serves the lesson while `run` runs it.
int serve_while(LessonServer& server, const std::function<int()>& run) {
  try {
    server.start();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  std::printf("serving the lesson: open %s\n", server.url().c_str());
  std::fflush(stdout);
  const int rc = run();
  server.stop();
  return rc;
}

int serve(ServeArgs& a) {
  if (!is_loopback(a.http.bind)) a.http.token = make_token();
  if (!a.panels)
    return run_lesson(a.live, [&a](LiveSession& session) {
      LessonServer server(session.view(), {&session.view()}, session.inbox(), a.http);
      return serve_while(server, [&] { return session.run(); });
    });
  if (a.panel_mu.empty()) {
    try {
      a.panel_mu = read_demo_file(default_demo_file()).mu;
    } catch (...) {
      return report_failure(std::current_exception());
    }
  }
  a.http.page = "/panels.html";
  return run_panel_lesson(a.live, a.panel_mu, [&a](PanelLesson& lesson) {
    LessonServer server(lesson.view(), lesson.pictures(), lesson.inbox(), a.http);
    return serve_while(server, [&] { return lesson.run(); });
  });
}
}  // namespace

void add_serve_command(CLI::App& app) {
  auto a = std::make_shared<ServeArgs>();
  a->live.scene = scenes_dir() + "/demo/live.toml";
  a->live.default_prefix = "runs/serve-";
  auto* c = app.add_subcommand("serve", "The live flow on a web page: sliders, charts, the paradox panel (docs/demo.md)");
  c->add_option("scene", a->live.scene, "Scene file (default: scenes/demo/live.toml)")->check(CLI::ExistingFile);
  c->add_option("--port", a->http.port, "TCP port (default 8080; 0 = any free port, printed)")->check(int_range(0, 65535));
  c->add_option("--bind", a->http.bind, "Address to listen on (default 127.0.0.1; any other prints a token URL)");
  c->add_option("--out,-o", a->live.out, "Folder for live.png, live.json, commands.log (default runs/serve-<scene>, with --panels runs/serve-<scene>-panels)");
  c->add_option("--set,-s", a->live.sets, "Override a scene key: key=value");
  c->add_option("--frame-interval", a->live.frame_interval, "Simulated time between frames")->check(positive());
  c->add_option("--duration", a->live.duration, "Stop after this simulated time (default: until quit)")->check(non_negative());
  c->add_option("--settle", a->live.settle, "Simulated time at the erase angle before going live")->check(non_negative());
  c->add_option("--replay", a->live.replay, "Replay a commands.log of an earlier lesson")->check(CLI::ExistingFile);
  add_threads(c, a->live.threads, "OpenMP threads (default: all cores)");
  c->add_flag("--force", a->live.force, "Overwrite an existing folder");
  c->add_flag("--panels", a->panels, "Several flows side by side, one per μ, stepped together (default: the demo's μ)");
  c->add_option("--panel-mu", a->panel_mu, "The panels' μ, e.g. 0.3,0.5,1 (with --panels)")->delimiter(',')->check(non_negative());
  c->callback([a] {
    std::signal(SIGPIPE, SIG_IGN);  // a browser closing its connection must not end the lesson
    std::exit(serve(*a));
  });
}

}  // namespace chute
