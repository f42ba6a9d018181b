#include "classroom/lesson_server.hpp"

#include <httplib.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "classroom/page_assets.hpp"
#include "classroom/panel_lesson.hpp"

namespace chute {

namespace {
using steady = std::chrono::steady_clock;

// httplib's own pool queues without bound; this one makes the accept loop wait instead, so a
// burst of connections waits in the kernel's listen backlog.
class BoundedPool : public httplib::TaskQueue {
 public:
  BoundedPool(int threads, std::size_t queue) : queue_(queue) {
    for (int k = 0; k < threads; ++k) workers_.emplace_back([this] { work(); });
  }
  void enqueue(std::function<void()> fn) override {
    std::unique_lock<std::mutex> lock(m_);
    room_.wait(lock, [&] { return jobs_.size() < queue_ || stop_; });
    jobs_.push_back(std::move(fn));
    ready_.notify_one();
  }
  void shutdown() override {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    ready_.notify_all();
    room_.notify_all();
    for (auto& t : workers_) t.join();
  }

 private:
  void work() {
    for (;;) {
      std::function<void()> fn;
      {
        std::unique_lock<std::mutex> lock(m_);
        ready_.wait(lock, [&] { return !jobs_.empty() || stop_; });
        if (jobs_.empty()) return;  // stopping, nothing left
        fn = std::move(jobs_.front());
        jobs_.pop_front();
      }
      room_.notify_one();
      fn();
    }
  }
  std::size_t queue_;
  std::mutex m_;
  std::condition_variable ready_, room_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> workers_;
  bool stop_ = false;
};

// Token bucket: `rate` per second sustained, up to `burst` at once.
struct Bucket {
  double tokens = 0;
  steady::time_point last{};
  bool take(double rate, double burst, steady::time_point now) {
    if (last == steady::time_point{}) tokens = burst;
    else tokens = std::min(burst, tokens + rate * std::chrono::duration<double>(now - last).count());
    last = now;
    if (tokens < 1) return false;
    tokens -= 1;
    return true;
  }
};

void reply_error(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(nlohmann::json{{"error", message}}.dump() + "\n", "application/json");
}

// Constant-time comparison, so the token cannot be guessed a character at a time.
bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

// The request's ?panel=K: 0 when absent, -1 (with the reply sent) when it names no panel.
int panel_of(const httplib::Request& req, httplib::Response& res, std::size_t panels) {
  if (!req.has_param("panel")) return 0;
  const std::string k = req.get_param_value("panel");
  char* end = nullptr;
  const long v = k.empty() ? 0 : std::strtol(k.c_str(), &end, 10);
  const std::string allowed = "; this lesson has panels 1 to " + std::to_string(panels);
  if (k.empty() || *end != '\0') {
    reply_error(res, 400, "panel '" + k + "' is not a panel number" + allowed);
    return -1;
  }
  if (v < 1 || v > long(panels)) {
    reply_error(res, 404, "no panel " + k + allowed);
    return -1;
  }
  return int(v);
}

std::string host_of(const std::string& host_header) {
  if (!host_header.empty() && host_header.front() == '[') return host_header.substr(0, host_header.find(']') + 1);
  return host_header.substr(0, host_header.find(':'));
}
}  // namespace

bool is_loopback(const std::string& bind) {
  return bind == "127.0.0.1" || bind == "localhost" || bind == "::1" || bind.rfind("127.", 0) == 0;
}

std::string make_token() {
  std::ifstream r("/dev/urandom", std::ios::binary);
  unsigned char b[16];
  if (!r.read(reinterpret_cast<char*>(b), sizeof b)) throw std::runtime_error("cannot read /dev/urandom for the token");
  std::string t;
  char h[3];
  for (unsigned char c : b) {
    std::snprintf(h, sizeof h, "%02x", c);
    t += h;
  }
  return t;
}

struct LessonServer::Impl {
  const LiveView& view;
  std::vector<const LiveView*> pictures;
  CommandInbox& inbox;
  ServeOptions opt;
  httplib::Server http;
  std::thread thread;
  int port = 0;
  std::mutex limits_m;
  std::map<std::string, Bucket> per_client;
  Bucket commands;

  Impl(const LiveView& v, std::vector<const LiveView*> p, CommandInbox& in, ServeOptions o)
      : view(v), pictures(std::move(p)), inbox(in), opt(std::move(o)) {}

  bool admit(const httplib::Request& req, httplib::Response& res);
  void routes();
  void command(const httplib::Request& req, httplib::Response& res);
};

// Every request: the token (when one is set), the Host (on the loopback), the request rate.
bool LessonServer::Impl::admit(const httplib::Request& req, httplib::Response& res) {
  if (!opt.token.empty()) {
    const std::string given = req.has_param("token") ? req.get_param_value("token") : req.get_header_value("X-ChuteLab-Token");
    if (!same_secret(given, opt.token)) {
      reply_error(res, 403, "this server needs the token printed when it started (open the URL it printed, ?token=...)");
      return false;
    }
  } else {
    const std::string h = host_of(req.get_header_value("Host"));
    if (!(h == "127.0.0.1" || h == "localhost" || h == "[::1]" || h.rfind("127.", 0) == 0)) {
      reply_error(res, 403, "Host '" + h + "' is not the loopback this server is bound to");
      return false;
    }
  }
  std::lock_guard<std::mutex> lock(limits_m);
  if (per_client.size() > 4096) per_client.clear();  // many addresses: forget them all rather than grow
  if (!per_client[req.remote_addr].take(opt.requests_per_s, opt.request_burst, steady::now())) {
    reply_error(res, 429, "too many requests: at most " + std::to_string(int(opt.requests_per_s)) + " a second per client");
    return false;
  }
  return true;
}

void LessonServer::Impl::command(const httplib::Request& req, httplib::Response& res) {
  std::string line = req.body;
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' ')) line.pop_back();
  if (line.find_first_of("\r\n") != std::string::npos) return reply_error(res, 400, "one command per request");
  std::string err;
  const auto cmd = parse_live_command(line, &err);
  if (!cmd) return reply_error(res, 400, err);
  if (cmd->kind == LiveCommand::Quit) return reply_error(res, 403, "'quit' is for the terminal that started the server");
  const int panel = panel_of(req, res, pictures.size());
  if (panel < 0) return;
  if (panel > 0 && !panel_may_take(line))
    return reply_error(res, 400, "'" + line + "' is for every panel at once (the panels keep one clock); send it without panel");
  if (panel > 0 && pictures.size() > 1) line = "panel " + std::to_string(panel) + " " + line;
  {
    std::lock_guard<std::mutex> lock(limits_m);
    if (!commands.take(opt.commands_per_s, opt.command_burst, steady::now()))
      return reply_error(res, 429, "too many commands: at most " + std::to_string(int(opt.commands_per_s)) + " a second");
  }
  if (!inbox.push(line, "web")) return reply_error(res, 503, "the flow has not yet taken the earlier commands; try again");
  res.status = 202;
  res.set_content(nlohmann::json{{"accepted", line}}.dump() + "\n", "application/json");
}

void LessonServer::Impl::routes() {
  http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    return admit(req, res) ? httplib::Server::HandlerResponse::Unhandled : httplib::Server::HandlerResponse::Handled;
  });
  http.Get("/api/state", [this](const httplib::Request& req, httplib::Response& res) {
    const auto f = view.latest();
    if (!f) return reply_error(res, 503, "no frame yet: the flow is starting");
    const std::string etag = "\"" + std::to_string(f->version) + "\"";
    res.set_header("Cache-Control", "no-store");
    res.set_header("ETag", etag);
    if (req.get_header_value("If-None-Match") == etag) {
      res.status = 304;
      return;
    }
    res.set_content(f->json, "application/json");
  });
  http.Get("/api/frame.png", [this](const httplib::Request& req, httplib::Response& res) {
    const int panel = panel_of(req, res, pictures.size());
    if (panel < 0) return;
    const auto f = pictures[std::size_t(std::max(1, panel) - 1)]->latest();
    if (!f || f->png.empty()) return reply_error(res, 404, "no picture (no frame yet, or no off-screen OpenGL here)");
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Frame-Version", std::to_string(f->version));
    res.set_content(f->png, "image/png");
  });
  http.Post("/api/command", [this](const httplib::Request& req, httplib::Response& res) { command(req, res); });
  // The page's own files, from memory; anything else is 404 (a path never reaches the disk).
  http.Get(R"(/[A-Za-z0-9_.\-]*)", [this](const httplib::Request& req, httplib::Response& res) {
    const PageAsset* a = find_page_asset(req.path == "/" ? opt.page : req.path);
    if (!a) return reply_error(res, 404, "no page '" + req.path + "' here; open /");
    res.set_header("Cache-Control", "no-cache");
    res.set_content(std::string(a->body), a->mime);
  });
  http.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    const char* why = res.status == 404 ? "no such page or API" : res.status == 413 ? "request too large" : "bad request";
    reply_error(res, res.status, std::string(why) + " (" + req.method + " " + req.path + ")");
  });
}

LessonServer::LessonServer(const LiveView& state, std::vector<const LiveView*> pictures, CommandInbox& inbox,
                           ServeOptions opt)
    : impl_(std::make_unique<Impl>(state, std::move(pictures), inbox, std::move(opt))) {
  Impl& m = *impl_;
  if (m.pictures.empty()) throw std::invalid_argument("a lesson server needs at least one picture view");
  if (!is_loopback(m.opt.bind) && m.opt.token.empty())
    throw std::invalid_argument("binding to " + m.opt.bind + " (not the loopback) needs a token");
  const int threads = m.opt.threads;
  const std::size_t queue = m.opt.queue;
  m.http.new_task_queue = [threads, queue] { return new BoundedPool(threads, queue); };
  // httplib's default also sets SO_REUSEPORT, which would let a second server share the port
  // silently (the kernel splitting the class between two lessons): address reuse only.
  m.http.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const void*>(&yes), sizeof yes);
  });
  m.http.set_payload_max_length(m.opt.max_body);
  m.http.set_read_timeout(5, 0);
  m.http.set_write_timeout(5, 0);
  m.http.set_keep_alive_max_count(4);
  m.http.set_keep_alive_timeout(2);
  m.routes();
}

LessonServer::~LessonServer() { stop(); }

void LessonServer::start() {
  Impl& m = *impl_;
  if (m.opt.port == 0) m.port = m.http.bind_to_any_port(m.opt.bind);
  else m.port = m.http.bind_to_port(m.opt.bind, m.opt.port) ? m.opt.port : -1;
  if (m.port <= 0)
    throw std::runtime_error("cannot listen on " + m.opt.bind + ":" + std::to_string(m.opt.port) +
                             " (in use, or not an address of this machine; --port, --bind)");
  m.thread = std::thread([&m] { m.http.listen_after_bind(); });
}

void LessonServer::stop() {
  Impl& m = *impl_;
  if (!m.thread.joinable()) return;
  m.http.stop();
  m.thread.join();
}

int LessonServer::port() const { return impl_->port; }

std::string LessonServer::url() const {
  const std::string host = impl_->opt.bind == "0.0.0.0" || impl_->opt.bind == "::" ? "HOST" : impl_->opt.bind;
  std::string u = "http://" + (host.find(':') != std::string::npos ? "[" + host + "]" : host) + ":" + std::to_string(port()) + "/";
  if (!impl_->opt.token.empty()) u += "?token=" + impl_->opt.token;
  return u;
}

}  // namespace chute
