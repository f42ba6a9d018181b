#pragma once
// The demo's pictures, in one place: side-by-side snapshots coloured by sliding state (one
// panel per μ, same camera and legend), a movie of the flows side by side, and the plot of
// ⟨V_x⟩, ⟨T⟩, ⟨χ⟩ and ζ against μ. Everything else in the demo is independent of render/.
#include <string>
#include <vector>

#include "classroom/demo_driver.hpp"

namespace chute {

// What each run must write so the pictures can be made afterwards (scene "key=value" items),
// given the simulated time of the shortest run (the movie spans it in demo.frames frames).
std::vector<std::string> demo_render_sets(const DemoSpec& spec, double run_duration);

struct DemoRenderResult {
  std::vector<std::string> files;  // written
  std::string note;                // why something was not made ("" = all made)
};

// Writes DIR/panels.png, DIR/movie.mp4 and DIR/plot.png from the run folders (points in μ order).
DemoRenderResult render_demo(const DemoSpec& spec, const std::string& dir, const std::vector<DemoPoint>& points);

}  // namespace chute
