#pragma once
// The live mode's command language (one line each: set mu 0.8, pause, ...), shared by standard
// input, the replayed commands.log and the web page, so every source is validated the same way;
// and the inbox through which the web server hands validated lines to the simulation thread.
#include <condition_variable>
#include <chrono>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

namespace chute {

struct LiveCommand {
  enum Kind { SetMu, SetTheta, SetEn, Color, Snapshot, Pause, Resume, Reset, Quit, Help } kind;
  double value = 0;   // for set
  std::string text;   // colour name
};

// Allowed ranges of the settable parameters (also shown by the page's sliders).
struct LiveRange {
  const char* key;
  double lo, hi;
  const char* unit;
};
const LiveRange& live_range(LiveCommand::Kind set_kind);

// Parses one line; on error returns nullopt and sets *error to a one-line message.
std::optional<LiveCommand> parse_live_command(const std::string& line, std::string* error);
std::string live_help();

// Lines from other threads (the web server) for the simulation thread, in arrival order.
// Bounded: a full inbox refuses (the caller answers "too many commands").
class CommandInbox {
 public:
  explicit CommandInbox(std::size_t capacity = 64) : capacity_(capacity) {}
  bool push(std::string line, std::string source);
  struct Item {
    std::string line, source;
  };
  std::optional<Item> pop();
  // Waits until a line arrives or the time has passed (a paused flow sleeps here).
  void wait_for(std::chrono::milliseconds ms);

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<Item> items_;
  std::size_t capacity_;
};

// Where a lesson's commands come from between two chunks of steps: first the inbox (the web
// server's), then what standard input has ready, never blocking a running flow. One per lesson
// loop: `live` and `serve --panels` take their commands the same way.
class CommandFeed {
 public:
  using Apply = std::function<void(const std::string& line, const std::string& source)>;
  CommandFeed(CommandInbox& inbox, bool read_stdin) : inbox_(&inbox), stdin_open_(read_stdin) {}
  // Hands every waiting line to apply. `paused` is read after the inbox's lines (one of them may
  // pause): a paused lesson waits up to 100 ms on standard input for its next line.
  void take(const bool& paused, const Apply& apply);
  // A paused lesson with standard input closed waits on the inbox instead (up to 100 ms).
  void idle();
  // The last line of standard input if it ended without a newline.
  void finish(const Apply& apply);

 private:
  CommandInbox* inbox_;
  bool stdin_open_;
  std::string pending_;  // standard input read but not yet a whole line
};

}  // namespace chute
