#pragma once
// From a scene to a running lesson, for `live` and `serve`: the run folder, the settled flow
// (pour or load the base, melt the lattice at the erase angle, then the scene's slope), the
// profile module's depth-average estimator and paradox settings from the scene's keys, and
// the reset to the flow as it was when the lesson started.
#include <functional>
#include <string>
#include <vector>

#include "classroom/live_session.hpp"

namespace chute {

struct LiveArgs {
  std::string scene, out, replay;
  std::vector<std::string> sets;
  double frame_interval = 1.0, duration = 0.0, settle = 5.0;
  int threads = 0;
  bool force = false;
  std::string default_prefix = "runs/live-";  // folder runs/live-<scene name> unless --out
};

// The one Run (run/run.hpp) makes the folder and the engine; bad input (scene keys, folder) is
// a message and exit code 2 before anything runs. Otherwise runs drive(session) and returns its
// exit code (failures while running mapped by report_failure).
int run_lesson(const LiveArgs& a, const std::function<int(LiveSession&)>& drive);

FrameRenderer live_frame_renderer();  // render/ supplies it (live_render.cpp)

}  // namespace chute
