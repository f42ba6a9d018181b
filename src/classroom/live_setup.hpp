#pragma once
// From a scene to a running lesson, for `live` and `serve`: the run folder, the settled flow
// (pour or load the base, melt the lattice at the erase angle, then the scene's slope), the
// profile module's depth-average estimator and paradox settings from the scene's keys, and
// the reset to the flow as it was when the lesson started.
#include <functional>
#include <string>
#include <vector>

#include "classroom/live_session.hpp"
#include "classroom/panel_lesson.hpp"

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

// `serve --panels`: one Run per μ (the scene with contact.mu set), folders DIR/mu_<μ> inside the
// lesson's folder DIR (--out, default runs/serve-<scene>-panels), each settled like run_lesson's,
// the threads shared out between the panels; then drive(lesson).
int run_panel_lesson(const LiveArgs& a, const std::vector<double>& mu, const std::function<int(PanelLesson&)>& drive);

// Pictures of width x height pixels; render/ supplies it (live_render.cpp).
FrameRenderer live_frame_renderer(int width, int height);

}  // namespace chute
