// `chutelab reproduce`: every paper figure from runs that reached their steady state (the
// sweeps of scenes/converged/, cheapest first, resumable), then DIR/reproduction.md.
// docs/reproduction.md.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "io/scene_error.hpp"
#include "run/install_paths.hpp"
#include "studies/reproduce/reproduce.hpp"
#include "studies/sweep/sweep_exec.hpp"

namespace chute {

namespace fs = std::filesystem;

void add_reproduce_command(CLI::App& app) {
  auto o = std::make_shared<ReproduceOptions>();
  auto figures = std::make_shared<std::string>();
  auto* c = app.add_subcommand("reproduce", "Run the paper's figures (converged: chains, adaptive stopping, bisection) "
                                            "and write DIR/reproduction.md");
  c->add_option("--fidelity", o->fidelity, "fast (the sweep files' own: k0/100, quarter base) or paper");
  c->add_option("--figures", *figures, "Comma-separated: 2, 3-7a, 3-7b, 3-7c, 8-9, 10, 8-10k10, validation (default: all but validation)");
  c->add_option("--out,-o", o->out, "Folder of the sweeps and reproduction.md (default: reproduction-<fidelity>)");
  add_jobs(c, o->jobs, "Chains (runs) at once");
  c->add_option("--sweeps", o->sweeps_dir, "Folder of the sweep files (default: scenes/converged)");
  c->add_flag("--dry-run", o->dry_run, "Print each figure's estimated cost with the adaptive protocol; run nothing");
  c->add_flag("--quiet,-q", o->quiet, "Only failures and the final line");
  c->callback([o, figures] {
    for (std::size_t a = 0; a <= figures->size();) {
      const std::size_t b = figures->find(',', a);
      const std::string id = figures->substr(a, b == std::string::npos ? std::string::npos : b - a);
      if (!id.empty()) o->figures.push_back(id);
      if (b == std::string::npos) break;
      a = b + 1;
    }
    if (o->sweeps_dir.empty()) o->sweeps_dir = scenes_dir() + "/converged";
    if (o->check_script.empty())
      for (const fs::path& p : {fs::path(o->sweeps_dir) / "../../scripts", fs::path(o->sweeps_dir) / "../scripts",
                                fs::path(source_dir()) / "scripts"})
        if (fs::is_regular_file(p / "reproduction_check.py")) {
          o->check_script = fs::canonical(p / "reproduction_check.py").string();
          break;
        }
    o->exe = self_executable();
    int rc = 1;
    try {
      rc = reproduce(*o);
    } catch (const SceneError& e) {  // a bad option or sweep file: nothing ran
      std::fprintf(stderr, "error: %s\n", e.what());
      rc = 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
    }
    std::exit(rc);
  });
}

}  // namespace chute
