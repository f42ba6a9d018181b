#include "classroom/live_session.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "chute/incline.hpp"
#include "io/run_folder.hpp"
#include "measure/json_number.hpp"

namespace chute {

void LiveView::publish(std::shared_ptr<const LiveFrame> f) {
  std::lock_guard<std::mutex> lock(m_);
  f_ = std::move(f);
}

std::shared_ptr<const LiveFrame> LiveView::latest() const {
  std::lock_guard<std::mutex> lock(m_);
  return f_;
}

namespace {
using wall_clock = std::chrono::steady_clock;

using json_out::num;  // (measure/json_number.hpp)

nlohmann::json averages_json(const LayerAverages& a) {
  return {{"vx", num(a.vx)}, {"T", num(a.T)}, {"Zc", num(a.Zc)}, {"chi", num(a.chi)},
          {"zeta", num(a.zeta)}, {"phi", num(a.phi)}, {"H", num(a.H)}};
}

double kinetic_energy_per_grain(const Grains& g) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < g.size(); ++i) n += g.fixed[i] ? 0 : 1;
  return n ? kinetic_energy(g) / double(n) : 0.0;
}
}  // namespace

std::vector<std::pair<double, std::string>> read_command_log(const std::string& path) {
  std::vector<std::pair<double, std::string>> script;
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read the replay file '" + path + "'");
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream in(line);
    std::string tt, st, rest;
    in >> tt >> st;
    if (tt.rfind("t=", 0) != 0) continue;
    std::getline(in, rest);
    const auto first = rest.find_first_not_of(' ');
    script.emplace_back(std::stod(tt.substr(2)), first == std::string::npos ? "" : rest.substr(first));
  }
  return script;
}

LiveSession::LiveSession(Engine& e, LiveOptions opt, FrameRenderer render, LayerEstimator est,
                         ParadoxOptions paradox, EngineReset reset)
    : e_(&e), opt_(std::move(opt)), render_(std::move(render)), est_(std::move(est)),
      reset_(std::move(reset)), lesson_(est_, paradox, 1500), rolling_(est_, opt_.window),
      chart_(est_, opt_.chart_frames) {
  theta_deg_ = opt_.theta_deg;
  if (!opt_.replay.empty()) script_ = read_command_log(opt_.replay);
}

void LiveSession::echo(const std::string& msg) const {
  std::printf("[t = %.2f] %s%s%s\n", e_->time(), opt_.name.c_str(), opt_.name.empty() ? "" : ": ", msg.c_str());
  std::fflush(stdout);
}

bool LiveSession::apply(const std::string& raw, const std::string& source) {
  std::string line = raw;
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  if (line.empty()) return true;
  std::string err;
  const auto cmd = parse_live_command(line, &err);
  if (!cmd) {
    std::fprintf(stderr, "error: %s\n", err.c_str());
    return false;
  }
  {
    std::ofstream log(opt_.dir + "/commands.log", std::ios::app);
    char b[64];
    std::snprintf(b, sizeof b, "t=%.6f step=%lld ", e_->time(), static_cast<long long>(e_->step()));
    log << b << line << "\n";
  }
  if (cmd->kind != LiveCommand::Help) lesson_.event(e_->time(), line, source);
  execute(*cmd);
  return true;
}

void LiveSession::execute(const LiveCommand& c) {
  ModelParams p = e_->model();
  const auto changed = [&] { lesson_.change(e_->time(), e_->model().mu, theta_deg_, e_->model().e_n); };
  switch (c.kind) {
    case LiveCommand::SetMu: p.mu = c.value; e_->set_model(p); changed(); echo("mu = " + std::to_string(p.mu)); break;
    case LiveCommand::SetEn: p.e_n = c.value; e_->set_model(p); changed(); echo("e_n = " + std::to_string(p.e_n)); break;
    case LiveCommand::SetTheta:
      tilt(*e_, c.value);
      theta_deg_ = c.value;
      changed();
      echo("theta = " + std::to_string(c.value) + " deg");
      break;
    case LiveCommand::Color:
      opt_.color = c.text;
      echo("colour by " + c.text);
      if (paused_) frame();  // otherwise the next frame shows it (a frame is one recorded step)
      break;
    case LiveCommand::Snapshot: {
      e_->advance_recording();
      const std::string png = opt_.dir + "/snapshot_" + std::to_string(++snapshots_) + ".png";
      const std::string bytes = render_ ? render_(snapshot(), opt_.color) : std::string();
      if (!bytes.empty()) write_text_atomic(png, bytes);
      echo("snapshot " + png);
      break;
    }
    case LiveCommand::Reset:
      if (!reset_) {
        echo("reset: not available here");
        break;
      }
      owned_ = reset_(*e_);
      e_ = owned_.get();
      theta_deg_ = opt_.theta_deg;
      changed();
      echo("reset: the flow is back at its start, mu = " + std::to_string(e_->model().mu));
      frame();
      break;
    case LiveCommand::Pause: paused_ = true; echo("paused"); frame(); break;  // the page says so at once
    case LiveCommand::Resume: paused_ = false; echo("resumed"); break;
    case LiveCommand::Quit: quit_ = true; echo("quit"); break;
    case LiveCommand::Help: echo(live_help()); break;
  }
}

Snapshot LiveSession::snapshot() const { return Snapshot{e_->view(), theta_deg_, opt_.z_base, "live", false}; }

double LiveSession::step_rate() const { return run_wall_s_ > 0 ? double(run_steps_) / run_wall_s_ : 0.0; }

nlohmann::json LiveSession::state_json(const Snapshot& s, const LayerAverages& now) const {
  nlohmann::json j;
  j["version"] = version_;
  j["t"] = s.time;
  j["step"] = s.step;
  j["mu"] = s.model.mu;
  j["theta_deg"] = s.theta_deg;
  j["e_n"] = s.model.e_n;
  j["k_n"] = s.model.k_n;
  j["paused"] = paused_;
  j["color"] = opt_.color;
  j["steps_per_s"] = step_rate();
  j["window_frames"] = rolling_.size();
  j["now"] = averages_json(now);
  j["averages"] = averages_json(mean_);
  auto hist = nlohmann::json::array();
  for (const auto& w : window_) hist.push_back({{"t", w.t}, {"vx", num(w.vx)}, {"T", num(w.T)}, {"Zc", num(w.Zc)}, {"chi", num(w.chi)}});
  j["history"] = hist;
  j["series"] = lesson_.series_json();
  j["events"] = lesson_.events_json();
  j["paradox"] = lesson_.paradox_json();
  nlohmann::json ranges;
  for (LiveCommand::Kind k : {LiveCommand::SetMu, LiveCommand::SetTheta, LiveCommand::SetEn})
    ranges[live_range(k).key] = {live_range(k).lo, live_range(k).hi};
  j["ranges"] = ranges;
  return j;
}

void LiveSession::write_static_page(const Snapshot& s, const LayerAverages& a, const LayerAverages& m) const {
  // A page that needs no server: the numbers are written into it, and it reloads itself.
  std::ostringstream h;
  h.precision(4);
  h << "<!doctype html><html><head><meta charset=\"utf-8\"><meta http-equiv=\"refresh\" content=\"2\">"
       "<title>ChuteLab live</title><style>body{font-family:sans-serif;background:#111;color:#eee;margin:1em}"
       "img{max-width:100%;border:1px solid #444}td{padding:0 1em}</style></head><body>"
    << "<h2>ChuteLab live: &mu; = " << s.model.mu << ", &theta; = " << s.theta_deg << "&deg;, e<sub>n</sub> = "
    << s.model.e_n << ", t = " << s.time << (paused_ ? " (paused)" : "") << "</h2>"
    << "<img src=\"live.png?t=" << s.step << "\" alt=\"live frame\">"
    << "<table><tr><th></th><th>now</th><th>last " << window_.size() << " frames</th></tr>"
    << "<tr><td>&lang;V<sub>x</sub>&rang;</td><td>" << a.vx << "</td><td>" << m.vx << "</td></tr>"
    << "<tr><td>&lang;T&rang;</td><td>" << a.T << "</td><td>" << m.T << "</td></tr>"
    << "<tr><td>&lang;Z<sub>c</sub>&rang;</td><td>" << a.Zc << "</td><td>" << m.Zc << "</td></tr>"
    << "<tr><td>&lang;&chi;&rang; (sliding)</td><td>" << a.chi << "</td><td>" << m.chi << "</td></tr>"
    << "<tr><td>&zeta; = &chi; Z<sub>c</sub></td><td>" << a.zeta << "</td><td>" << m.zeta << "</td></tr>"
    << "</table><p>Depth averages over the flowing layer, T by the paper's Eq. (1) in each depth bin. "
    << "Type commands in the terminal running <code>chutelab live</code>: " << live_help() << "</p></body></html>\n";
  write_text_atomic(opt_.dir + "/live.html", h.str());
}

void LiveSession::frame() {
  e_->advance_recording();
  const Snapshot s = snapshot();
  const LayerAverages now = est_.instant(s);
  window_.push_back(now);
  while (window_.size() > opt_.window) window_.pop_front();
  mean_ = rolling_.add(s);
  lesson_.frame(s, chart_.add(s), kinetic_energy_per_grain(s.grains));
  auto f = std::make_shared<LiveFrame>();
  f->version = ++version_;
  if (render_) f->png = render_(s, opt_.color);
  state_ = state_json(s, now);
  f->json = state_.dump() + "\n";
  if (!f->png.empty()) write_text_atomic(opt_.dir + "/live.png", f->png);  // viewers never see half a file
  write_text_atomic(opt_.dir + "/live.json", f->json);
  if (opt_.static_page) write_static_page(s, now, mean_);
  view_.publish(std::move(f));
}

void LiveSession::start() {
  if (opt_.read_stdin) echo("live: " + live_help());  // a panel lesson says it once for all
  lesson_.change(e_->time(), e_->model().mu, theta_deg_, e_->model().e_n);
  frame();
}

void LiveSession::advance_to(double t) {
  if (paused_) return;
  const auto steps = std::llround((t - e_->time()) / e_->model().dt);
  if (steps <= 0) return;
  const auto t0 = wall_clock::now();
  e_->advance(steps);
  run_steps_ += steps;
  run_wall_s_ += std::chrono::duration<double>(wall_clock::now() - t0).count();
}

void LiveSession::finish() {
  frame();
  std::printf("live%s%s: %lld steps in %.1f s of running (%.0f steps/s, pictures included)\n", opt_.name.empty() ? "" : " ",
              opt_.name.c_str(), static_cast<long long>(run_steps_), run_wall_s_, step_rate());
}

int LiveSession::run() {
  const double dt = e_->model().dt;
  const auto frame_steps = std::max<std::int64_t>(2, std::llround(opt_.frame_interval / dt));
  const auto chunk = std::max<std::int64_t>(1, std::min<std::int64_t>(frame_steps - 1, 200));
  const double t_end = opt_.duration > 0 ? e_->time() + opt_.duration : INFINITY;
  start();
  CommandFeed feed(inbox_, opt_.read_stdin);
  const auto take = [this](const std::string& line, const std::string& source) { apply(line, source); };
  std::int64_t since_frame = 0;
  while (!quit_ && e_->time() < t_end) {
    while (script_pos_ < script_.size() && script_[script_pos_].first <= e_->time() + 0.5 * dt)
      apply(script_[script_pos_++].second, "replay");
    feed.take(paused_, take);
    if (quit_) break;
    if (paused_) {
      feed.idle();
      continue;
    }
    const auto t0 = wall_clock::now();
    e_->advance(chunk);
    since_frame += chunk;
    if (since_frame + 1 >= frame_steps) {
      frame();
      since_frame = 0;
    }
    run_steps_ += chunk;
    run_wall_s_ += std::chrono::duration<double>(wall_clock::now() - t0).count();
  }
  feed.finish(take);
  finish();
  return 0;
}

}  // namespace chute
