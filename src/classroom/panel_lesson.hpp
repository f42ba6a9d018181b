#pragma once
// `chutelab serve --panels`: the demo's several μ side by side on one page, each a LiveSession
// of its own (picture, averages, charts, commands.log in its folder), stepped together.
//
// The panels keep one clock: the lesson advances a common target time in chunks and steps
// every panel to within half of its own step of that target (panels may have different time
// steps, e.g. after `set e_n`), so their simulated times never drift apart, whatever each
// panel costs in wall time. The panels step in parallel on a fixed set of worker threads;
// their pictures are drawn one after another on the lesson's own thread, which holds the
// process's one off-screen OpenGL context (render/offscreen_gl).
//
// Commands: a line goes to every panel, or with "panel K " before it (K = 1 … N, left to
// right) to panel K only; pause, resume, quit and help are the lesson's (every panel), so the
// clocks stay together. The web page sends the panel as ?panel=K.
#include <memory>
#include <string>
#include <vector>

#include "classroom/live_session.hpp"

namespace chute {

struct PanelOptions {
  std::string dir;              // the lesson's folder (panels.json, commands.log)
  double frame_interval = 1.0;  // simulated time between frames (every panel at once)
  double duration = 0.0;        // stop after this simulated time (0 = until quit)
  std::string replay;           // a commands.log of an earlier panel lesson
  bool read_stdin = true;
  int workers = 1;              // threads stepping the panels
};

// "panel 2 set mu 0.8" -> panel 2, "set mu 0.8"; a line without the prefix -> panel 0 (all).
// False, with a one-line *error, when the prefix names no panel in 1 … panels.
bool split_panel_line(const std::string& line, std::size_t panels, int* panel, std::string* rest, std::string* error);
// Whether a command may go to one panel only (not pause, resume, quit, help).
bool panel_may_take(const std::string& command);

class PanelLesson {
 public:
  PanelLesson(std::vector<std::unique_ptr<LiveSession>> panels, PanelOptions opt);
  ~PanelLesson();
  PanelLesson(const PanelLesson&) = delete;
  PanelLesson& operator=(const PanelLesson&) = delete;

  int run();  // until quit (or the end of duration); the exit code
  // Applies one line ("set mu 0.8", "panel 2 reset") now; false on a bad line (said on stderr).
  bool apply(const std::string& line, const std::string& source = "stdin");

  CommandInbox& inbox() { return inbox_; }
  const LiveView& view() const { return view_; }  // every panel's state in one JSON
  std::vector<const LiveView*> pictures() const;  // panel K's picture: pictures()[K - 1]
  std::size_t size() const { return panels_.size(); }
  const LiveSession& panel(std::size_t k) const { return *panels_.at(k); }  // 0-based
  double time() const { return t_; }             // the lesson's clock

 private:
  class Stepper;
  void step_all(double t);
  void frame_all();
  void publish();

  std::vector<std::unique_ptr<LiveSession>> panels_;
  PanelOptions opt_;
  std::unique_ptr<Stepper> stepper_;
  CommandInbox inbox_;
  LiveView view_;
  std::uint64_t version_ = 0;
  double t_ = 0;
  bool paused_ = false, quit_ = false;
};

}  // namespace chute
