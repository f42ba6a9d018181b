#include "classroom/live_session.hpp"

#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "io/run_folder.hpp"

namespace chute {

std::string live_help() {
  return "commands: set mu X | set theta DEG | set e_n X | color sliding|coordination|velocity | "
         "snapshot | pause | resume | quit | help";
}

std::optional<LiveCommand> parse_live_command(const std::string& line, std::string* error) {
  std::istringstream in(line);
  std::string w, a, extra;
  in >> w;
  auto fail = [&](const std::string& m) -> std::optional<LiveCommand> {
    *error = m + " (" + live_help() + ")";
    return std::nullopt;
  };
  if (w.empty()) return fail("empty command");
  if (w == "set") {
    std::string key, val;
    in >> key >> val >> extra;
    if (key.empty() || val.empty() || !extra.empty()) return fail("usage: set mu|theta|e_n VALUE");
    double v = 0;
    try {
      std::size_t used = 0;
      v = std::stod(val, &used);
      if (used != val.size() || !std::isfinite(v)) throw std::invalid_argument(val);
    } catch (...) {
      return fail("'" + val + "' is not a number");
    }
    if (key == "mu") {
      if (v < 0 || v > 100) return fail("mu = " + val + " is out of range; allowed: [0, 100]");
      return LiveCommand{LiveCommand::SetMu, v, ""};
    }
    if (key == "theta") {
      if (v < 0 || v > 89) return fail("theta = " + val + " is out of range; allowed: [0, 89] degrees");
      return LiveCommand{LiveCommand::SetTheta, v, ""};
    }
    if (key == "e_n") {
      if (v < 0.01 || v > 1) return fail("e_n = " + val + " is out of range; allowed: [0.01, 1]");
      return LiveCommand{LiveCommand::SetEn, v, ""};
    }
    return fail("unknown parameter '" + key + "'; settable: mu, theta, e_n");
  }
  in >> a >> extra;
  if (w == "color" || w == "colour") {
    if (a != "sliding" && a != "coordination" && a != "velocity")
      return fail("unknown colouring '" + a + "'; allowed: sliding, coordination, velocity");
    return LiveCommand{LiveCommand::Color, 0, a};
  }
  const bool known = w == "snapshot" || w == "pause" || w == "resume" || w == "quit" || w == "exit" || w == "help";
  if (!known) return fail("unknown command '" + w + "'");
  if (!a.empty()) return fail("'" + w + "' takes no argument");
  if (w == "snapshot") return LiveCommand{LiveCommand::Snapshot, 0, ""};
  if (w == "pause") return LiveCommand{LiveCommand::Pause, 0, ""};
  if (w == "resume") return LiveCommand{LiveCommand::Resume, 0, ""};
  if (w == "quit" || w == "exit") return LiveCommand{LiveCommand::Quit, 0, ""};
  if (w == "help") return LiveCommand{LiveCommand::Help, 0, ""};
  return fail("unknown command '" + w + "'");
}

InstantAverages instant_averages(const Snapshot& s) {
  InstantAverages a;
  a.t = s.time;
  a.mu = s.model.mu;
  a.theta = s.theta_deg;
  a.e_n = s.model.e_n;
  const Grains& g = s.grains;
  double m = 0;
  Vec3 p = Vec3::Zero(), p2 = Vec3::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.fixed[i]) continue;
    m += g.m[i];
    p += g.m[i] * g.v[i];
    p2 += g.m[i] * g.v[i].cwiseProduct(g.v[i]);
    ++n;
  }
  if (n == 0) return a;
  const Vec3 mean = p / m;
  a.vx = mean.x();
  a.T = ((p2 / m) - mean.cwiseProduct(mean)).sum() / 3.0;
  if (s.contacts) {
    double contacts = 0, sliding = 0;
    for (const auto& c : *s.contacts) {
      // Each contact counts for both its grains when both flow, once with a base grain.
      contacts += (g.fixed[c.i] ? 0 : 1) + (g.fixed[c.j] ? 0 : 1);
      sliding += c.sliding;
    }
    a.Zc = contacts / double(n);
    a.chi = s.contacts->empty() ? 0.0 : sliding / double(s.contacts->size());
    a.zeta = a.chi * a.Zc;
  }
  return a;
}

LiveSession::LiveSession(Engine& e, LiveOptions opt, FrameRenderer render)
    : e_(e), opt_(std::move(opt)), render_(std::move(render)) {
  if (!opt_.replay.empty()) {
    std::ifstream f(opt_.replay);
    if (!f) throw std::runtime_error("cannot read the replay file '" + opt_.replay + "'");
    std::string line;
    while (std::getline(f, line)) {
      // Lines of commands.log: "t=12.5000 step=1234 set mu 0.8"
      double t = 0;
      std::istringstream in(line);
      std::string tt, st;
      in >> tt >> st;
      if (tt.rfind("t=", 0) != 0) continue;
      t = std::stod(tt.substr(2));
      std::string rest;
      std::getline(in, rest);
      script_.emplace_back(t, rest.substr(rest.find_first_not_of(' ') == std::string::npos ? 0 : rest.find_first_not_of(' ')));
    }
  }
}

void LiveSession::echo(const std::string& msg) {
  std::printf("[t = %.2f] %s\n", e_.time(), msg.c_str());
  std::fflush(stdout);
}

bool LiveSession::apply(const std::string& raw) {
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
    std::snprintf(b, sizeof b, "t=%.6f step=%lld ", e_.time(), static_cast<long long>(e_.step()));
    log << b << line << "\n";
  }
  ModelParams p = e_.model();
  switch (cmd->kind) {
    case LiveCommand::SetMu: p.mu = cmd->value; e_.set_model(p); echo("mu = " + std::to_string(p.mu)); break;
    case LiveCommand::SetEn: p.e_n = cmd->value; e_.set_model(p); echo("e_n = " + std::to_string(p.e_n)); break;
    case LiveCommand::SetTheta: e_.set_theta(cmd->value); echo("theta = " + std::to_string(cmd->value) + " deg"); break;
    case LiveCommand::Color:
      opt_.color = cmd->text;
      echo("colour by " + cmd->text);
      if (paused_) frame();  // otherwise the next frame shows it (a frame is one recorded step)
      break;
    case LiveCommand::Snapshot: {
      e_.advance_recording();
      const std::string png = opt_.dir + "/snapshot_" + std::to_string(++snapshots_) + ".png";
      if (render_) render_(e_.snapshot("live"), opt_.color, png);
      echo("snapshot " + png);
      break;
    }
    case LiveCommand::Pause: paused_ = true; echo("paused"); frame(); break;  // the page says so at once
    case LiveCommand::Resume: paused_ = false; echo("resumed"); break;
    case LiveCommand::Quit: quit_ = true; echo("quit"); break;
    case LiveCommand::Help: echo(live_help()); break;
  }
  return true;
}

void LiveSession::write_outputs(const Snapshot& s, const InstantAverages& a) {
  window_.push_back(a);
  while (window_.size() > opt_.window) window_.pop_front();
  InstantAverages m;
  for (const auto& w : window_) {
    m.vx += w.vx; m.T += w.T; m.Zc += w.Zc; m.chi += w.chi; m.zeta += w.zeta;
  }
  const double k = double(window_.size());
  m.vx /= k; m.T /= k; m.Zc /= k; m.chi /= k; m.zeta /= k;
  nlohmann::json j;
  j["t"] = s.time;
  j["step"] = s.step;
  j["mu"] = s.model.mu;
  j["theta_deg"] = s.theta_deg;
  j["e_n"] = s.model.e_n;
  j["k_n"] = s.model.k_n;
  j["paused"] = paused_;
  j["color"] = opt_.color;
  j["window_frames"] = window_.size();
  j["averages"] = {{"vx", m.vx}, {"T", m.T}, {"Zc", m.Zc}, {"chi", m.chi}, {"zeta", m.zeta}};
  j["now"] = {{"vx", a.vx}, {"T", a.T}, {"Zc", a.Zc}, {"chi", a.chi}, {"zeta", a.zeta}};
  auto hist = nlohmann::json::array();
  for (const auto& w : window_)
    hist.push_back({{"t", w.t}, {"vx", w.vx}, {"T", w.T}, {"Zc", w.Zc}, {"chi", w.chi}, {"mu", w.mu}, {"theta_deg", w.theta}});
  j["history"] = hist;
  write_text_atomic(opt_.dir + "/live.json", j.dump(2) + "\n");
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
    << "</table><p>Type commands in the terminal running <code>chutelab live</code>: " << live_help()
    << "</p></body></html>\n";
  write_text_atomic(opt_.dir + "/live.html", h.str());
}

void LiveSession::render_live_png(const Snapshot& s) {
  if (!render_) return;
  const std::string tmp = opt_.dir + "/live.png.tmp.png";
  render_(s, opt_.color, tmp);
  std::rename(tmp.c_str(), (opt_.dir + "/live.png").c_str());  // atomic: viewers never see half a file
}

void LiveSession::frame() {
  e_.advance_recording();
  const Snapshot s = e_.snapshot("live");
  render_live_png(s);
  write_outputs(s, instant_averages(s));
}

int LiveSession::run() {
  const double dt = e_.model().dt;
  const auto frame_steps = std::max<std::int64_t>(2, std::llround(opt_.frame_interval / dt));
  const auto chunk = std::max<std::int64_t>(1, std::min<std::int64_t>(frame_steps - 1, 200));
  const double t_end = opt_.duration > 0 ? e_.time() + opt_.duration : INFINITY;
  echo("live: " + live_help());
  frame();
  std::string pending;
  bool stdin_open = opt_.read_stdin;
  std::int64_t since_frame = 0;
  while (!quit_ && e_.time() < t_end) {
    // Replayed commands at their simulated times.
    while (script_pos_ < script_.size() && script_[script_pos_].first <= e_.time() + 0.5 * dt)
      apply(script_[script_pos_++].second);
    // Commands typed (or piped) on standard input, without blocking the flow.
    if (stdin_open) {
      pollfd pfd{0, POLLIN, 0};
      while (stdin_open && ::poll(&pfd, 1, paused_ ? 100 : 0) > 0) {
        char buf[512];
        const ssize_t r = ::read(0, buf, sizeof buf);
        if (r <= 0) { stdin_open = false; break; }
        pending.append(buf, static_cast<std::size_t>(r));
        std::size_t nl;
        while ((nl = pending.find('\n')) != std::string::npos) {
          apply(pending.substr(0, nl));
          pending.erase(0, nl + 1);
        }
      }
    }
    if (quit_) break;
    if (paused_) {
      if (!stdin_open) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    e_.advance(chunk);
    since_frame += chunk;
    if (since_frame + 1 >= frame_steps) {
      frame();
      since_frame = 0;
    }
  }
  if (!pending.empty()) apply(pending);
  frame();
  return 0;
}

}  // namespace chute
