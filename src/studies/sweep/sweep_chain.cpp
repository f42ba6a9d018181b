#include "studies/sweep/sweep_chain.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <numeric>

#include "studies/sweep/sweep_fidelity.hpp"

namespace chute {

namespace fs = std::filesystem;

ChainOrder chain_order(const std::vector<double>& values, long start) {
  ChainOrder c;
  std::vector<std::size_t> by_value(values.size());
  std::iota(by_value.begin(), by_value.end(), std::size_t(0));
  std::stable_sort(by_value.begin(), by_value.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  if (by_value.empty()) return c;
  // Position of the start in value order: the largest value when none is given.
  std::size_t s = by_value.size() - 1;
  if (start >= 0) s = std::size_t(std::find(by_value.begin(), by_value.end(), std::size_t(start)) - by_value.begin());
  c.order.push_back(by_value[s]);
  c.parent.push_back(-1);
  for (std::size_t k = s; k-- > 0;) {  // down from the start
    c.order.push_back(by_value[k]);
    c.parent.push_back(long(by_value[k + 1]));
  }
  for (std::size_t k = s + 1; k < by_value.size(); ++k) {  // up from the start
    c.order.push_back(by_value[k]);
    c.parent.push_back(long(by_value[k - 1]));
  }
  return c;
}

void build_chains(SweepSpec& s) {
  s.chains.clear();
  s.chain_forks.clear();
  long axis = -1;
  for (std::size_t a = 0; a < s.axes.size(); ++a)
    if (s.axes[a].chain) axis = long(a);
  if (axis < 0) {
    for (std::size_t i = 0; i < s.points.size(); ++i) s.chains.push_back({i});
    s.chain_forks.assign(s.chains.size(), 0);
    return;
  }
  const SweepAxis& ax = s.axes[std::size_t(axis)];
  std::vector<double> vals;
  for (auto& v : ax.values) vals.push_back(std::stod(v.front()));
  const ChainOrder co = chain_order(vals, ax.chain_start);
  // Outward from a start with values on both sides: the branch above begins after the start and
  // the values below it (the first position whose parent is the start, other than position 1).
  std::size_t fork = 0;
  for (std::size_t k = 2; k < co.order.size(); ++k)
    if (co.parent[k] == long(co.order[0])) fork = k;
  // Points that share every other axis' values form one chain; chains in order of their first point.
  std::map<std::vector<std::size_t>, std::vector<std::size_t>> by_rest;  // rest of the indices -> point per value
  std::vector<std::vector<std::size_t>> keys_in_order;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    std::vector<std::size_t> rest = s.points[i].axis_index;
    rest.erase(rest.begin() + axis);
    auto& slot = by_rest[rest];
    if (slot.empty()) {
      slot.assign(ax.size(), 0);
      keys_in_order.push_back(rest);
    }
    slot[s.points[i].axis_index[std::size_t(axis)]] = i;
  }
  for (auto& key : keys_in_order) {
    const auto& point_of_value = by_rest[key];
    std::vector<std::size_t> chain;
    for (std::size_t k = 0; k < co.order.size(); ++k) {
      const std::size_t p = point_of_value[co.order[k]];
      chain.push_back(p);
      s.points[p].parent = co.parent[k] < 0 ? -1 : long(point_of_value[std::size_t(co.parent[k])]);
    }
    s.chains.push_back(std::move(chain));
    s.chain_forks.push_back(fork);
  }
}

void link_chains(SweepSpec& s, const std::string& out_dir) {
  const std::string root = fs::absolute(out_dir).lexically_normal().string();
  const std::vector<std::string>& stages = s.stage_names;
  for (auto& pt : s.points) {
    if (pt.parent < 0) continue;
    // No erase stage: the state it starts from is a flow at a neighbouring value already.
    for (auto& kv : fidelity_field_overrides("erase_duration", 0.0, stages)) pt.sets.push_back(kv);
    pt.sets.push_back("initial_state=\"" + (fs::path(root) / s.points[std::size_t(pt.parent)].name / "final_state.h5").string() + "\"");
  }
}

void propagate_chain_reruns(const SweepSpec& s, std::vector<PointPlan>& plans) {
  for (const auto& chain : s.chains)
    for (std::size_t p : chain) {
      const long parent = s.points[p].parent;
      if (parent < 0 || plans[p].action != PointAction::Skip) continue;
      const PointAction pa = plans[std::size_t(parent)].action;
      if (pa == PointAction::Run || pa == PointAction::Resume) {
        plans[p].action = PointAction::Run;
        plans[p].note = "the point it starts from (" + s.points[std::size_t(parent)].name + ") reruns";
      }
    }
}

const std::vector<std::vector<std::size_t>> chains_of(const SweepSpec& s) {
  if (!s.chains.empty() || s.points.empty()) return s.chains;
  std::vector<std::vector<std::size_t>> one;
  for (std::size_t i = 0; i < s.points.size(); ++i) one.push_back({i});
  return one;
}

std::vector<std::size_t> chains_with_work(const SweepSpec& s, const std::vector<PointPlan>& plans) {
  std::vector<std::size_t> out;
  const auto chains = chains_of(s);
  for (std::size_t c = 0; c < chains.size(); ++c)
    for (std::size_t p : chains[c])
      if (plans[p].action == PointAction::Run || plans[p].action == PointAction::Resume) {
        out.push_back(c);
        break;
      }
  return out;
}

ChainScheduler::ChainScheduler(const SweepSpec& s, const std::vector<PointPlan>& plans, ExecOptions o,
                               std::size_t capacity, std::vector<PointResult>& results, Callback on_start,
                               Callback on_done)
    : s_(s), chains_(chains_of(s)), forks_(s.chain_forks), plans_(plans), capacity_(std::max<std::size_t>(1, capacity)), results_(results),
      on_start_(std::move(on_start)), on_done_(std::move(on_done)), pool_(s, std::move(o), capacity_) {}

bool ChainScheduler::busy() const {
  if (pool_.running() > 0) return true;
  return !stop_requested() && (!queued_.empty() || !active_.empty());
}

void ChainScheduler::add(std::size_t chain) { queued_.push_back({chain, 0, chains_[chain].size(), -1}); }

void ChainScheduler::fork_if_due(Active& a) {
  const std::size_t fork = a.chain < forks_.size() ? forks_[a.chain] : 0;
  if (fork == 0 || a.pos != 1 || a.end <= fork) return;
  queued_.push_front({a.chain, fork, a.end, -1});  // first in line: its parent has ended
  a.end = fork;
}

long ChainScheduler::next_point(Active& a) {
  const auto& chain = chains_[a.chain];
  for (; a.pos < a.end; ++a.pos) {
    fork_if_due(a);
    if (a.pos >= a.end) break;
    const std::size_t p = chain[a.pos];
    const PointAction act = plans_[p].action;
    if (act == PointAction::Skip || act == PointAction::Invalid) continue;  // results known already
    const long parent = s_.points[p].parent;
    if (parent >= 0 && results_[std::size_t(parent)].status != "ok") {
      const PointResult& pr = results_[std::size_t(parent)];
      results_[p].status = "not_run";
      results_[p].error = "its chain ended at " + s_.points[std::size_t(parent)].name + " (" + pr.status + ")";
      if (on_done_) on_done_(p);
      continue;
    }
    return long(a.pos++);
  }
  return -1;
}

bool ChainScheduler::poll() {
  bool any = false;
  for (auto& [p, r] : pool_.reap()) {
    results_[p] = r;
    if (on_done_) on_done_(p);
    for (auto& a : active_)
      if (a.running == long(p)) a.running = -1;
    any = true;
  }
  if (stop_requested()) return any;
  while (active_.size() < capacity_ && !queued_.empty()) {
    active_.push_back(queued_.front());
    queued_.pop_front();
  }
  for (std::size_t k = 0; k < active_.size();) {
    Active& a = active_[k];
    if (a.running >= 0) {
      ++k;
      continue;
    }
    const long pos = next_point(a);
    if (pos < 0) {  // this chain is done; a queued one takes its place
      active_.erase(active_.begin() + std::ptrdiff_t(k));
      if (!queued_.empty()) {
        active_.push_back(queued_.front());
        queued_.pop_front();
      }
      any = true;
      continue;
    }
    const std::size_t p = chains_[a.chain][std::size_t(pos)];
    try {
      pool_.start(p, plans_[p].action);
      a.running = long(p);
      if (on_start_) on_start_(p);
    } catch (const std::exception& e) {
      results_[p].status = "failed";
      results_[p].error = e.what();
      if (on_done_) on_done_(p);
    }
    any = true;
    ++k;
  }
  return any;
}

}  // namespace chute

namespace chute {

void run_points_locally(const SweepSpec& s, const std::vector<PointPlan>& plans, const ExecOptions& o,
                        std::size_t jobs, std::vector<PointResult>& results,
                        const std::function<void(std::size_t)>& on_start,
                        const std::function<void(std::size_t)>& on_done) {
  ChainScheduler sched(s, plans, o, jobs, results, on_start, on_done);
  for (std::size_t c : chains_with_work(s, plans)) sched.add(c);
  while (sched.busy())
    if (!sched.poll()) sleep_briefly();
}

}  // namespace chute
