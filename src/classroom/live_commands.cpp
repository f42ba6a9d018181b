#include "classroom/live_commands.hpp"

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

}  // namespace chute
