#pragma once
// Live mode: a flow that runs until told to stop, steered from standard input (set mu/theta/e_n,
// colour, snapshot, pause, resume, quit), writing DIR/live.png, DIR/live.json and DIR/live.html
// each frame and logging every command with its simulated time so a lesson can be replayed.
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/engine.hpp"

namespace chute {

struct LiveCommand {
  enum Kind { SetMu, SetTheta, SetEn, Color, Snapshot, Pause, Resume, Quit, Help } kind;
  double value = 0;        // for set
  std::string text;        // colour name
};

// Parses one line; on error returns nullopt and sets *error to a one-line message.
std::optional<LiveCommand> parse_live_command(const std::string& line, std::string* error);
std::string live_help();

// Depth-averaged state of the flowing layer at one instant (contacts from a record step).
struct InstantAverages {
  double t = 0, vx = 0, T = 0, Zc = 0, chi = 0, zeta = 0, mu = 0, theta = 0, e_n = 0;
};
InstantAverages instant_averages(const Snapshot& s);

// Renders one frame to a PNG path (supplied by render/ through the app).
using FrameRenderer = std::function<void(const Snapshot& s, const std::string& color, const std::string& png)>;

struct LiveOptions {
  std::string dir;
  double frame_interval = 1.0;  // simulated time between frames
  double duration = 0.0;        // stop after this simulated time (0 = until quit)
  std::size_t window = 20;      // frames in the rolling averages
  std::string color = "sliding";
  std::string replay;           // a commands.log to replay instead of (or before) stdin
  bool read_stdin = true;
};

class LiveSession {
 public:
  LiveSession(Engine& e, LiveOptions opt, FrameRenderer render);
  // Runs until quit (or end of duration). Returns the exit code.
  int run();
  // Applies one command line now (echo + log). Public for tests and replay.
  bool apply(const std::string& line);

 private:
  void frame();
  void render_live_png(const Snapshot& s);
  void write_outputs(const Snapshot& s, const InstantAverages& a);
  void echo(const std::string& msg);

  Engine& e_;
  LiveOptions opt_;
  FrameRenderer render_;
  std::deque<InstantAverages> window_;
  bool paused_ = false, quit_ = false;
  int snapshots_ = 0;
  std::vector<std::pair<double, std::string>> script_;  // replayed commands (time, line)
  std::size_t script_pos_ = 0;
};

}  // namespace chute
