// Subcommand live: a continuously running flow that a teacher steers from the keyboard.
#include <memory>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "classroom/live_setup.hpp"

namespace chute {

void add_live_command(CLI::App& app) {
  auto a = std::make_shared<LiveArgs>();
  auto* c = app.add_subcommand("live", "Run a flow continuously, steered from standard input (set mu 0.8, quit, ...)");
  c->add_option("scene", a->scene, "Scene file (TOML)")->required()->check(CLI::ExistingFile);
  c->add_option("--out,-o", a->out, "Folder for live.png, live.json, live.html, commands.log");
  c->add_option("--set,-s", a->sets, "Override a scene key: key=value");
  c->add_option("--frame-interval", a->frame_interval, "Simulated time between frames")->check(positive());
  c->add_option("--duration", a->duration, "Stop after this simulated time (default: until quit)")->check(non_negative());
  c->add_option("--settle", a->settle, "Simulated time at the erase angle before going live")->check(non_negative());
  c->add_option("--replay", a->replay, "Replay a commands.log of an earlier lesson")->check(CLI::ExistingFile);
  add_threads(c, a->threads, "OpenMP threads (default: all cores)");
  c->add_flag("--force", a->force, "Overwrite an existing folder");
  c->callback([a] { std::exit(run_lesson(*a, [](LiveSession& s) { return s.run(); })); });
}

}  // namespace chute
