// Subcommands run and check (demo: cmd_demo.cpp).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "run/preflight.hpp"
#include "run/run.hpp"

namespace chute {

void add_run_commands(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* run = app.add_subcommand("run", "Run a scene and write its run folder");
  run->add_option("scene", args->scene, "Scene file (TOML); optional with --resume, where it must match");
  auto* out = run->add_option("--out,-o", args->out, "Run folder (default: runs/<scene name>)");
  auto resume_dir = std::make_shared<std::string>();
  run->add_option("--resume", *resume_dir,
                  "Continue the run in RUN_DIR from its newest checkpoint (bit for bit with the same threads)")
      ->excludes(out);
  run->add_option("--set,-s", args->sets, "Override a scene key: key=value (repeatable)");
  add_threads(run, args->threads, "OpenMP threads (default: all cores)");
  run->add_flag("--force", args->force, "Overwrite an existing run folder");
  run->add_flag("--quiet,-q", args->quiet, "No progress output");
  run->callback([args, resume_dir] {
    RunArgs a = *args;
    if (!resume_dir->empty()) {
      a.resume = true;
      a.out = *resume_dir;
    }
    std::exit(run_scene(a));
  });

  auto check_args = std::make_shared<RunArgs>();
  auto* check = app.add_subcommand(
      "check", "Every check `run` makes, without running: scene, initial_state, run folder; prints the grain counts");
  check->add_option("scene", check_args->scene, "Scene file (TOML)")->required();
  check->add_option("--out,-o", check_args->out, "Run folder the run would write (default: runs/<scene name>)");
  check->add_option("--set,-s", check_args->sets, "Override a scene key: key=value (repeatable)");
  add_threads(check, check_args->threads, "OpenMP threads the run would use (default: all cores)");
  check->add_flag("--force", check_args->force, "The run would overwrite an existing run folder");
  check->callback([check_args] { std::exit(check_run(*check_args)); });
}

}  // namespace chute
