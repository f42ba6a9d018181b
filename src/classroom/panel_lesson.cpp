#include "classroom/panel_lesson.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <thread>

#include "io/run_folder.hpp"

namespace chute {

// Runs a job on every panel at once: the calling thread and workers - 1 threads of its own,
// kept for the whole lesson (an engine's OpenMP threads then stay with the thread that made
// them instead of being made again each chunk).
class PanelLesson::Stepper {
 public:
  explicit Stepper(int workers) {
    for (int k = 1; k < workers; ++k) threads_.emplace_back([this] { loop(); });
  }
  ~Stepper() {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
      ++generation_;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }
  // job(i) for i in [0, n), spread over the threads; rethrows the first failure.
  void run(std::size_t n, const std::function<void(std::size_t)>& job) {
    {
      std::lock_guard<std::mutex> l(m_);
      job_ = &job;
      n_ = n;
      next_ = 0;
      busy_ = threads_.size();
      error_ = nullptr;
      ++generation_;
    }
    wake_.notify_all();
    work();
    std::unique_lock<std::mutex> l(m_);
    done_.wait(l, [&] { return busy_ == 0; });
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void loop() {
    std::uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> l(m_);
        wake_.wait(l, [&] { return generation_ != seen; });
        seen = generation_;
        if (stop_) return;
      }
      work();
      {
        std::lock_guard<std::mutex> l(m_);
        --busy_;
      }
      done_.notify_one();
    }
  }
  void work() {
    for (std::size_t i; (i = next_.fetch_add(1)) < n_;) {
      try {
        (*job_)(i);
      } catch (...) {
        std::lock_guard<std::mutex> l(m_);
        if (!error_) error_ = std::current_exception();
      }
    }
  }
  std::vector<std::thread> threads_;
  std::mutex m_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t n_ = 0, busy_ = 0;
  std::atomic<std::size_t> next_{0};
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

bool split_panel_line(const std::string& line, std::size_t panels, int* panel, std::string* rest, std::string* error) {
  std::istringstream in(line);
  std::string w;
  in >> w;
  *panel = 0;
  *rest = line;
  if (w != "panel") return true;
  std::string k;
  in >> k;
  char* end = nullptr;
  const long v = k.empty() ? 0 : std::strtol(k.c_str(), &end, 10);
  if (k.empty() || *end != '\0' || v < 1 || v > long(panels)) {
    *error = "'panel " + k + "' names no panel; this lesson has panels 1 to " + std::to_string(panels) +
             " (panel K COMMAND, e.g. panel 1 set mu 0.8)";
    return false;
  }
  *panel = int(v);
  std::getline(in, *rest);
  const auto first = rest->find_first_not_of(' ');
  *rest = first == std::string::npos ? "" : rest->substr(first);
  return true;
}

bool panel_may_take(const std::string& command) {
  std::string error;
  const auto c = parse_live_command(command, &error);
  return c && c->kind != LiveCommand::Pause && c->kind != LiveCommand::Resume && c->kind != LiveCommand::Quit &&
         c->kind != LiveCommand::Help;
}

PanelLesson::PanelLesson(std::vector<std::unique_ptr<LiveSession>> panels, PanelOptions opt)
    : panels_(std::move(panels)), opt_(std::move(opt)),
      stepper_(std::make_unique<Stepper>(std::max(1, std::min<int>(opt_.workers, int(panels_.size()))))) {
  if (panels_.empty()) throw std::invalid_argument("a panel lesson needs at least one panel");
  t_ = panels_.front()->engine().time();
}

PanelLesson::~PanelLesson() = default;

std::vector<const LiveView*> PanelLesson::pictures() const {
  std::vector<const LiveView*> v;
  for (const auto& p : panels_) v.push_back(&p->view());
  return v;
}

bool PanelLesson::apply(const std::string& raw, const std::string& source) {
  std::string line = raw;
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  if (line.empty()) return true;
  int panel = 0;
  std::string command, error;
  if (!split_panel_line(line, panels_.size(), &panel, &command, &error)) {
    std::fprintf(stderr, "error: %s\n", error.c_str());
    return false;
  }
  const auto c = parse_live_command(command, &error);
  if (!c) {
    std::fprintf(stderr, "error: %s\n", error.c_str());
    return false;
  }
  if (panel > 0 && !panel_may_take(command)) {
    std::fprintf(stderr, "error: '%s' is for every panel at once (the panels keep one clock)\n", command.c_str());
    return false;
  }
  {
    std::ofstream log(opt_.dir + "/commands.log", std::ios::app);
    char b[64];
    std::snprintf(b, sizeof b, "t=%.6f panels=%zu ", t_, panels_.size());
    log << b << line << "\n";
  }
  if (c->kind == LiveCommand::Pause) paused_ = true;
  if (c->kind == LiveCommand::Resume) paused_ = false;
  if (c->kind == LiveCommand::Quit) quit_ = true;
  if (c->kind == LiveCommand::Help) {
    std::printf("%s; before a command, panel K (1 to %zu) sends it to that panel only\n", live_help().c_str(),
                panels_.size());
    std::fflush(stdout);
    return true;
  }
  for (std::size_t k = 0; k < panels_.size(); ++k)
    if (panel == 0 || std::size_t(panel) == k + 1) panels_[k]->apply(command, source);
  publish();
  return true;
}

void PanelLesson::step_all(double t) {
  stepper_->run(panels_.size(), [&](std::size_t k) { panels_[k]->advance_to(t); });
}

void PanelLesson::frame_all() {
  for (auto& p : panels_) p->frame();  // one thread: the off-screen context is current here
  publish();
}

void PanelLesson::publish() {
  nlohmann::json j, panels = nlohmann::json::array(), points = nlohmann::json::array();
  for (std::size_t k = 0; k < panels_.size(); ++k) {
    nlohmann::json s = panels_[k]->state();
    s["panel"] = k + 1;
    if (s.contains("paradox"))
      for (auto p : s["paradox"]["points"]) {
        p["panel"] = k + 1;
        points.push_back(std::move(p));
      }
    panels.push_back(std::move(s));
  }
  j["version"] = ++version_;
  j["t"] = t_;
  j["paused"] = paused_;
  j["panels"] = std::move(panels);
  j["paradox"] = {{"points", std::move(points)}};
  auto f = std::make_shared<LiveFrame>();
  f->version = version_;
  f->json = j.dump() + "\n";
  write_text_atomic(opt_.dir + "/panels.json", f->json);
  view_.publish(std::move(f));
}

int PanelLesson::run() {
  const auto script = opt_.replay.empty() ? std::vector<std::pair<double, std::string>>{} : read_command_log(opt_.replay);
  std::size_t next_line = 0;
  double dt_min = INFINITY;
  for (auto& p : panels_) dt_min = std::min(dt_min, p->engine().model().dt);
  // Chunks of at most 200 of the shortest step, a whole number of them per frame.
  const double chunk = opt_.frame_interval / std::max(1.0, std::ceil(opt_.frame_interval / (200 * dt_min)));
  std::printf("panels: %s; before a command, panel K (1 to %zu) sends it to that panel only\n", live_help().c_str(),
              panels_.size());
  for (auto& p : panels_) p->start();
  publish();
  const double t_start = t_;
  const auto wall0 = std::chrono::steady_clock::now();
  const double t_end = opt_.duration > 0 ? t_ + opt_.duration : INFINITY;
  double next_frame = t_ + opt_.frame_interval;
  CommandFeed feed(inbox_, opt_.read_stdin);
  const auto take = [this](const std::string& line, const std::string& source) { apply(line, source); };
  while (!quit_ && t_ < t_end) {
    while (next_line < script.size() && script[next_line].first <= t_ + 1e-9) apply(script[next_line++].second, "replay");
    feed.take(paused_, take);
    if (quit_) break;
    if (paused_) {
      feed.idle();
      continue;
    }
    t_ = std::min(t_ + chunk, next_frame);
    step_all(t_);
    if (t_ >= next_frame - 1e-9 * opt_.frame_interval) {
      frame_all();
      next_frame += opt_.frame_interval;
    }
  }
  feed.finish(take);
  for (auto& p : panels_) p->finish();
  publish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::printf("panels: %.1f time units in %.1f s of wall time, pauses included (%.2f per second), %zu panels, %d stepping threads\n",
              t_ - t_start, wall, wall > 0 ? (t_ - t_start) / wall : 0.0, panels_.size(),
              std::max(1, std::min<int>(opt_.workers, int(panels_.size()))));
  return 0;
}

}  // namespace chute
