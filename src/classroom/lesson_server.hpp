#pragma once
// The classroom's web server (`chutelab serve`): one page, its scripts and styles from memory
// (compiled into the binary: no file is ever named by a request), the latest frame's picture
// and state, and commands that go through the same validation as standard input.
//
// Bounds: bodies of at most max_body bytes, a token bucket of requests per client address and
// one of commands for the whole class, a fixed pool of worker threads with a bounded queue (a
// burst waits in the kernel's backlog instead of growing memory), short read/write timeouts.
// Bound to the loopback by default; any other address needs the token printed in the URL, and
// on the loopback the Host header must name the loopback (no DNS-rebinding from a web site).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "classroom/live_session.hpp"
#include "classroom/live_commands.hpp"

namespace chute {

struct ServeOptions {
  std::string bind = "127.0.0.1";
  int port = 8080;                 // 0 = any free port (tests)
  std::string token;               // "" = none asked (loopback only)
  std::size_t max_body = 512;      // bytes of a command request
  // Per client address, sustained and at once: a class of 30 polling pages from one address (the
  // loopback, or a school's NAT) makes about 110 requests a second.
  double requests_per_s = 400;
  double request_burst = 800;
  double commands_per_s = 5;       // for the whole class
  double command_burst = 20;
  int threads = 4;                 // worker threads
  std::size_t queue = 64;          // accepted connections waiting for a worker
  std::string page = "/";          // the page asset served at / (serve --panels: /panels.html)
};

bool is_loopback(const std::string& bind);
// 32 hex digits from the system's random source.
std::string make_token();

// The API: GET /api/state (the state view's JSON), GET /api/frame.png?panel=K (panel K's
// picture, K = 1 … pictures.size(), default 1), POST /api/command?panel=K (one command line;
// without panel, every panel). With several panels a command for one panel reaches the inbox
// as "panel K COMMAND" (panel_lesson.hpp); a panel that does not exist is a 404, a panel that
// is not a number a 400, and pause, resume, quit and help for one panel a 400.
class LessonServer {
 public:
  LessonServer(const LiveView& state, std::vector<const LiveView*> pictures, CommandInbox& inbox, ServeOptions opt);
  ~LessonServer();
  LessonServer(const LessonServer&) = delete;
  LessonServer& operator=(const LessonServer&) = delete;

  // Binds (std::runtime_error naming the address and port when it cannot) and serves in a
  // thread of its own until stop().
  void start();
  void stop();
  int port() const;
  std::string url() const;  // what to open, token included

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace chute
