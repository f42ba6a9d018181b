// Subcommands render (pictures and movies of a run folder) and bench-render (speed of
// pictures and VTK files). The work is in render/; this file only reads the command line.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "image.hpp"
#include "io/output_file.hpp"
#include "run/exit_codes.hpp"
#include "render_bench.hpp"
#include "run_render.hpp"

namespace chute {

namespace {

struct RenderArgs {
  std::string run_dir, color = "sliding", out, movie;
  int frame = -1;  // -1: the last
  bool last = false, no_cull = false, force = false;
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
    if (!std::filesystem::is_directory(a.run_dir)) throw InputError("no run folder '" + a.run_dir + "'");
    // The output is checked before anything is read or drawn: its extension chooses the
    // format, an existing file is kept without --force.
    if (!a.movie.empty()) check_output_file(a.movie, a.force, {".mp4"});
    else if (!a.out.empty()) check_output_file(a.out, a.force, picture_extensions());
    if (!a.movie.empty()) {
      const int n = render_run_movie(a.run_dir, o, a.movie, a.fps, [](int k, int n) {
        std::fprintf(stderr, "\rframe %d / %d", k, n);
        if (k == n) std::fprintf(stderr, "\n");
      });
      std::printf("%s: %d frames at %g fps\n", a.movie.c_str(), n, a.fps);
      return 0;
    }
    const int frame = a.last ? -1 : a.frame;
    const std::string out = frame_picture(a.run_dir, frame, o, a.out);
    if (a.out.empty()) check_output_file(out, a.force, picture_extensions());  // the default name, too
    std::printf("%s\n", render_run_frame(a.run_dir, frame, o, out).c_str());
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
  auto* step = r->add_option("--frame", a->frame, "Frame N of vtk/grains_NNNNNN.vtu, counted from 0 (default: the last)")
                   ->check(int_range(0, 1000000000));
  auto* last = r->add_flag("--last", a->last, "The last frame (the default)");
  step->excludes(last);
  add_retired_option(r, "--step",
                     "render --step is now --frame N (a frame of vtk/, counted from 0; a step is an integration step "
                     "everywhere else)");
  r->add_option("--color", a->color, "Colouring: sliding (categorical), coordination, velocity")
      ->check(CLI::IsMember({"sliding", "coordination", "velocity"}));
  auto* out = r->add_option("--out,-o", a->out,
                            "Picture file, .png or .jpg (default: ./<run folder name>_<color>_frame_NNNNNN.png; "
                            "the run folder is never written unless named here)");
  r->add_flag("--force", a->force, "Overwrite the picture or movie if it exists");
  r->add_option("--width", a->width, "Picture width, pixels")->check(int_range(16, 8192));
  r->add_option("--height", a->height, "Picture height, pixels")->check(int_range(16, 8192));
  auto* movie = r->add_option("--movie", a->movie, "Encode every frame into this .mp4 file instead (ffmpeg)");
  r->add_option("--fps", a->fps, "Movie frame rate")->check(num_range(0.1, 240.0));
  r->add_option("--vmax", a->vmax, "Top of the velocity colour bar, sqrt(gd) (default: largest speed; in movies, of the last frame)")
      ->check(non_negative());
  r->add_flag("--no-cull", a->no_cull, "Draw every grain (skip the hidden-grain test; slower, same picture)");
  movie->excludes(step)->excludes(out);
  r->callback([a] { std::exit(do_render(*a)); });

  auto b = std::make_shared<RenderBenchOptions>();
  auto* bench = app.add_subcommand("bench-render", "Time pictures (sphere impostors, software OpenGL) and VTK file writing");
  bench->add_option("--grains", b->grains, "Flowing grains")->check(int_range(1, 10000000));
  bench->add_option("--width", b->width, "Picture width, pixels")->check(int_range(16, 8192));
  bench->add_option("--height", b->height, "Picture height, pixels")->check(int_range(16, 8192));
  bench->add_option("--frames", b->frames, "Timed frames (after one untimed)")->check(int_range(1, 1000));
  bench->add_option("--keep", b->keep_png, "Write the first picture to this PNG");
  bench->add_flag("--json", b->json, "Print the figures as JSON");
  bench->callback([b] { std::exit(run_render_bench(*b)); });
}

}  // namespace chute
