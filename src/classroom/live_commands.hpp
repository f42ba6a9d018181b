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

}  // namespace chute
