// Subcommands run and check (demo: cmd_demo.cpp).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/commands.hpp"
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
  run->add_option("--threads,-j", args->threads, "OpenMP threads (default: all cores)")->check(CLI::Range(0, 1024));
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
  auto* check = app.add_subcommand("check", "Validate a scene without running it");
  check->add_option("scene", check_args->scene, "Scene file (TOML)")->required();
  check->add_option("--set,-s", check_args->sets, "Override a scene key: key=value");
  check->callback([check_args] { std::exit(check_scene(check_args->scene, check_args->sets)); });
}

}  // namespace chute
