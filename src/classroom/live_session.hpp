#pragma once
// Live mode: a flow that runs until told to stop, steered by commands (set mu/theta/e_n, colour,
// snapshot, pause, resume, reset, quit) from standard input, a replayed commands.log or the web
// page of `chutelab serve` (through the inbox), writing DIR/live.png, DIR/live.json and
// DIR/live.html each frame and logging every command with its simulated time so a lesson can
// be replayed. Its numbers are the profile module's depth averages (measure/layer_averages).
#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "classroom/lesson_record.hpp"
#include "classroom/live_commands.hpp"
#include "engine/engine.hpp"
#include "measure/layer_averages.hpp"

namespace chute {

// One frame as the page is sent it: the picture's PNG bytes and the state as JSON text,
// both made once by the simulation thread, however many clients read them.
struct LiveFrame {
  std::uint64_t version = 0;
  std::string png, json;
};

// The latest frame, shared between the simulation thread and the server's threads.
class LiveView {
 public:
  void publish(std::shared_ptr<const LiveFrame> f);
  std::shared_ptr<const LiveFrame> latest() const;

 private:
  mutable std::mutex m_;
  std::shared_ptr<const LiveFrame> f_;
};

// Renders one frame as PNG bytes ("" = no picture; render/ supplies it through the app).
using FrameRenderer = std::function<std::string(const Snapshot& s, const std::string& color)>;
// The engine back at the lesson's start (grains and parameters), its clock where `now` is.
using EngineReset = std::function<std::unique_ptr<Engine>(const Engine& now)>;

struct LiveOptions {
  std::string dir;
  double theta_deg = 0.0;       // the chute's inclination at the start (and after a reset)
  double z_base = 0.0;          // base surface height (z = 0 of profiles)
  double frame_interval = 1.0;  // simulated time between frames
  double duration = 0.0;        // stop after this simulated time (0 = until quit)
  std::size_t window = 20;      // frames in the rolling averages
  std::size_t chart_frames = 5; // frames pooled in each point of the charts
  std::string color = "sliding";
  std::string replay;           // a commands.log to replay instead of (or before) stdin
  bool read_stdin = true;
  bool static_page = true;      // write live.html (the page that needs no server)
  std::string name;             // said before each echoed line ("panel 2 (mu = 0.5)"), "" = none
};

// Lines of a commands.log ("t=12.500000 step=1234 set mu 0.8"): (time, command) in order.
std::vector<std::pair<double, std::string>> read_command_log(const std::string& path);

class LiveSession {
 public:
  // e is the Run's engine; after a reset the session runs one of its own.
  LiveSession(Engine& e, LiveOptions opt, FrameRenderer render, LayerEstimator est,
              ParadoxOptions paradox, EngineReset reset = {});
  // Runs until quit (or end of duration). Returns the exit code.
  int run();
  // Applies one command line now (echo + log). Public for tests and replay.
  bool apply(const std::string& line, const std::string& source = "stdin");

  CommandInbox& inbox() { return inbox_; }
  const LiveView& view() const { return view_; }
  const Engine& engine() const { return *e_; }
  // What the session's measurements read: the engine's view, the chute's inclination and base.
  Snapshot snapshot() const;
  // Steps per wall second over the session's running (unpaused) time, frames included.
  double step_rate() const;

  // The parts of run(), for a lesson that steps several sessions together (PanelLesson).
  void start();               // says the commands, marks the first visit, draws the first frame
  void advance_to(double t);  // steps until the clock is within half a step of t
  void frame();               // one recorded step: averages, charts, picture, state
  void finish();              // the last frame and the step-rate line
  bool paused() const { return paused_; }
  bool quit_requested() const { return quit_; }
  const nlohmann::json& state() const { return state_; }  // the last frame's state
 private:
  void execute(const LiveCommand& c);
  nlohmann::json state_json(const Snapshot& s, const LayerAverages& now) const;
  void write_static_page(const Snapshot& s, const LayerAverages& now, const LayerAverages& mean) const;
  void echo(const std::string& msg) const;

  Engine* e_;                     // the engine now running
  std::unique_ptr<Engine> owned_; // after a reset: the engine back at the lesson's start
  double theta_deg_ = 0.0;        // the chute's inclination now
  LiveOptions opt_;
  FrameRenderer render_;
  LayerEstimator est_;
  EngineReset reset_;
  LessonRecord lesson_;
  LayerRolling rolling_;               // the last `window` frames pooled: the table's averages
  LayerRolling chart_;                 // the last few frames pooled: the charts' points
  LayerAverages mean_;
  std::deque<LayerAverages> window_;   // the last `window` frames' own values (live.json history)
  CommandInbox inbox_;
  LiveView view_;
  nlohmann::json state_;
  std::uint64_t version_ = 0;
  bool paused_ = false, quit_ = false;
  int snapshots_ = 0;
  std::vector<std::pair<double, std::string>> script_;  // replayed commands (time, line)
  std::size_t script_pos_ = 0;
  std::int64_t run_steps_ = 0;
  double run_wall_s_ = 0;
};

}  // namespace chute
