#pragma once
// The rendering benchmark (`chutelab bench-render`): a dense chute of N grains built on a
// jittered lattice, with contacts between touching neighbours, rendered and written as VTK
// files repeatedly. Prints seconds per frame; not a test.
#include <cstddef>
#include <string>

namespace chute {

struct RenderBenchOptions {
  std::size_t grains = 25000;   // flowing grains (plus one base layer)
  int width = 1600, height = 1200;
  int frames = 5;               // timed frames after a first, untimed one
  std::string keep_png;         // write the first picture here ("" = no)
  bool json = false;            // machine-readable output
};

int run_render_bench(const RenderBenchOptions& o);  // exit code

}  // namespace chute
