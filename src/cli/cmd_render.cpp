// Subcommands render (pictures and movies of a run folder) and bench-render (speed of
// pictures and VTK files). The work is in render/; this file only reads the command line.
#include <cstdio>
#include <memory>

#include "cli/commands.hpp"
#include "run/exit_codes.hpp"
#include "render_bench.hpp"
#include "run_render.hpp"

namespace chute {

namespace {

struct RenderArgs {
  std::string run_dir, color = "sliding", out, movie;
  int step = -1;
  bool last = false, no_cull = false;
  int width = 1600, height = 1200;
  double fps = 10, vmax = 0;
};

int do_render(const RenderArgs& a) {
  try {
    RenderOptions o;
    try {
      o.color = parse_color_by(a.color);
    } catch (const std::invalid_argument& e) {  // names the allowed colourings
      throw InputError(e.what());
    }
    o.width = a.width;
    o.height = a.height;
    o.velocity_max = a.vmax;
    o.cull_hidden = !a.no_cull;
    if (!a.movie.empty()) {
      const int n = render_run_movie(a.run_dir, o, a.movie, a.fps, [](int k, int n) {
        std::fprintf(stderr, "\rframe %d / %d", k, n);
        if (k == n) std::fprintf(stderr, "\n");
      });
      std::printf("%s: %d frames at %g fps\n", a.movie.c_str(), n, a.fps);
      return 0;
    }
    std::printf("%s\n", render_run_frame(a.run_dir, a.last ? -1 : a.step, o, a.out).c_str());
    return 0;
  } catch (...) {
    return report_failure(std::current_exception());
  }
}

}  // namespace

void add_render_commands(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  auto* r = app.add_subcommand("render", "Picture or movie of a run folder's vtk/ series (off-screen, no display needed)");
  r->add_option("run_dir", a->run_dir, "Run folder (written with output.vtk_interval > 0)")->required();
  auto* step = r->add_option("--step", a->step, "Frame N of vtk/grains_NNNNNN.vtu (default: the last)")->check(CLI::NonNegativeNumber);
  auto* last = r->add_flag("--last", a->last, "The last frame (the default)");
  step->excludes(last);
  r->add_option("--color", a->color, "Colouring: sliding (categorical), coordination, velocity")
      ->check(CLI::IsMember({"sliding", "coordination", "velocity"}));
  auto* out = r->add_option("--out,-o", a->out, "PNG file (default: RUN_DIR/images/<color>_frame_NNNNNN.png)");
  r->add_option("--width", a->width, "Picture width, pixels")->check(CLI::Range(16, 8192));
  r->add_option("--height", a->height, "Picture height, pixels")->check(CLI::Range(16, 8192));
  auto* movie = r->add_option("--movie", a->movie, "Encode every frame into this MP4 instead (ffmpeg)");
  r->add_option("--fps", a->fps, "Movie frame rate")->check(CLI::Range(0.1, 240.0));
  r->add_option("--vmax", a->vmax, "Top of the velocity colour bar, sqrt(gd) (default: largest speed; in movies, of the last frame)")
      ->check(CLI::NonNegativeNumber);
  r->add_flag("--no-cull", a->no_cull, "Draw every grain (skip the hidden-grain test; slower, same picture)");
  movie->excludes(step)->excludes(out);
  r->callback([a] { std::exit(do_render(*a)); });

  auto b = std::make_shared<RenderBenchOptions>();
  auto* bench = app.add_subcommand("bench-render", "Time pictures (sphere impostors, software OpenGL) and VTK file writing");
  bench->add_option("--grains", b->grains, "Flowing grains")->check(CLI::Range(1, 10000000));
  bench->add_option("--width", b->width, "Picture width, pixels")->check(CLI::Range(16, 8192));
  bench->add_option("--height", b->height, "Picture height, pixels")->check(CLI::Range(16, 8192));
  bench->add_option("--frames", b->frames, "Timed frames (after one untimed)")->check(CLI::Range(1, 1000));
  bench->add_option("--keep", b->keep_png, "Write the first picture to this PNG");
  bench->add_flag("--json", b->json, "Print the figures as JSON");
  bench->callback([b] { std::exit(run_render_bench(*b)); });
}

}  // namespace chute
