#include "classroom/live_commands.hpp"

#include <poll.h>
#include <unistd.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace chute {

const LiveRange& live_range(LiveCommand::Kind k) {
  static const LiveRange mu{"mu", 0.0, 100.0, ""}, theta{"theta", 0.0, 89.0, " degrees"}, e_n{"e_n", 0.01, 1.0, ""};
  switch (k) {
    case LiveCommand::SetMu: return mu;
    case LiveCommand::SetTheta: return theta;
    case LiveCommand::SetEn: return e_n;
    default: throw std::logic_error("live_range: not a settable parameter");
  }
}

std::string live_help() {
  return "commands: set mu X | set theta DEG | set e_n X | color sliding|coordination|velocity | "
         "snapshot | pause | resume | reset | quit | help";
}

namespace {
std::optional<LiveCommand> parse_set(std::istringstream& in, const std::function<std::optional<LiveCommand>(const std::string&)>& fail);
}  // namespace

std::optional<LiveCommand> parse_live_command(const std::string& line, std::string* error) {
  std::istringstream in(line);
  std::string w, a, extra;
  in >> w;
  auto fail = [&](const std::string& m) -> std::optional<LiveCommand> {
    *error = m + " (" + live_help() + ")";
    return std::nullopt;
  };
  if (w.empty()) return fail("empty command");
  if (w == "set") return parse_set(in, fail);
  in >> a >> extra;
  if (w == "color" || w == "colour") {
    if (a != "sliding" && a != "coordination" && a != "velocity")
      return fail("unknown colouring '" + a + "'; allowed: sliding, coordination, velocity");
    if (!extra.empty()) return fail("'color' takes one argument");
    return LiveCommand{LiveCommand::Color, 0, a};
  }
  static const std::pair<const char*, LiveCommand::Kind> words[] = {
      {"snapshot", LiveCommand::Snapshot}, {"pause", LiveCommand::Pause}, {"resume", LiveCommand::Resume},
      {"reset", LiveCommand::Reset},       {"quit", LiveCommand::Quit},   {"exit", LiveCommand::Quit},
      {"help", LiveCommand::Help}};
  for (const auto& [word, kind] : words) {
    if (w != word) continue;
    if (!a.empty()) return fail("'" + w + "' takes no argument");
    return LiveCommand{kind, 0, ""};
  }
  return fail("unknown command '" + w + "'");
}

namespace {
std::optional<LiveCommand> parse_set(std::istringstream& in,
                                     const std::function<std::optional<LiveCommand>(const std::string&)>& fail) {
  std::string key, val, extra;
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
  for (LiveCommand::Kind k : {LiveCommand::SetMu, LiveCommand::SetTheta, LiveCommand::SetEn}) {
    const LiveRange& r = live_range(k);
    if (key != r.key) continue;
    if (v < r.lo || v > r.hi) {
      std::ostringstream m;
      m << key << " = " << val << " is out of range; allowed: [" << r.lo << ", " << r.hi << "]" << r.unit;
      return fail(m.str());
    }
    return LiveCommand{k, v, ""};
  }
  return fail("unknown parameter '" + key + "'; settable: mu, theta, e_n");
}
}  // namespace

bool CommandInbox::push(std::string line, std::string source) {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (items_.size() >= capacity_) return false;
    items_.push_back({std::move(line), std::move(source)});
  }
  cv_.notify_one();
  return true;
}

std::optional<CommandInbox::Item> CommandInbox::pop() {
  std::lock_guard<std::mutex> lock(m_);
  if (items_.empty()) return std::nullopt;
  Item it = std::move(items_.front());
  items_.pop_front();
  return it;
}

void CommandInbox::wait_for(std::chrono::milliseconds ms) {
  std::unique_lock<std::mutex> lock(m_);
  cv_.wait_for(lock, ms, [&] { return !items_.empty(); });
}

void CommandFeed::take(const bool& paused, const Apply& apply) {
  while (auto item = inbox_->pop()) apply(item->line, item->source);
  pollfd pfd{0, POLLIN, 0};
  while (stdin_open_ && ::poll(&pfd, 1, paused ? 100 : 0) > 0) {
    char buf[512];
    const ssize_t r = ::read(0, buf, sizeof buf);
    if (r <= 0) {
      stdin_open_ = false;
      break;
    }
    pending_.append(buf, static_cast<std::size_t>(r));
    std::size_t nl;
    while ((nl = pending_.find('\n')) != std::string::npos) {
      const std::string one = pending_.substr(0, nl);
      pending_.erase(0, nl + 1);
      apply(one, "stdin");
    }
  }
}

void CommandFeed::idle() {
  if (!stdin_open_) inbox_->wait_for(std::chrono::milliseconds(100));
}

void CommandFeed::finish(const Apply& apply) {
  if (!pending_.empty()) apply(pending_, "stdin");
  pending_.clear();
}

}  // namespace chute
