#pragma once
// Continuation chains (docs/sweeps.md, "Chains"): a [[vary]] axis declared `chain = true` runs
// its points in order, each from the previous point's final state (initial_state, no erase
// stage), so that a point relaxes from a nearby steady flow instead of from the erase angle.
// Every other combination of axis values is an independent chain; a sweep without a chain
// axis is a set of chains of one point, run exactly as before.
//
// A chain is one unit of work: locally up to --jobs chains run at once (one point of each at a
// time), under mpirun each rank runs whole chains. A chain run outward from a start value forks
// once its start point has ended: the branch above the start depends on the start point alone,
// so locally it runs beside the branch below (as a unit of its own, needing a free job); on an
// MPI rank (one job) it runs after the branch below, on that rank's disk. A point that fails (or is invalid, or is
// interrupted) ends its chain: the points warm-started from it, directly or not, are `not_run`
// with the reason; the other chains go on.
#include <cstddef>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "studies/sweep/sweep_exec.hpp"
#include "studies/sweep/sweep_plan.hpp"
#include "studies/sweep/sweep_spec.hpp"

namespace chute {

// The order in which a chain axis of n values runs, and each position's parent (the position
// it starts from; -1: the first point, which runs the normal protocol). Without a start value
// (start < 0) the chain runs from its largest value down (θ chains: from a flowing state, as
// θ_stop is measured); with one, outward from it: the values below it in decreasing order, each
// from the one above, then the values above it in increasing order, each from the one below.
struct ChainOrder {
  std::vector<std::size_t> order;  // value indices in run order
  std::vector<long> parent;        // parent[k]: value index the k-th run starts from, -1 none
};
ChainOrder chain_order(const std::vector<double>& values, long start);

// Fills s.chains and every point's parent from the chain axis (if any). Called by the parser.
void build_chains(SweepSpec& s);

// The warm starts: every point with a parent starts from <out_dir>/<parent>/final_state.h5
// without its erase stage. Must be called once the sweep folder is known, before planning, on
// every MPI rank alike.
void link_chains(SweepSpec& s, const std::string& out_dir);

// A point whose parent reruns (its final state will change) reruns too, even if it finished.
void propagate_chain_reruns(const SweepSpec& s, std::vector<PointPlan>& plans);

// Runs chains: at most `capacity` at once, one point of each at a time, each chain's points in
// order. Never blocks: poll() starts what may start and reaps what has finished.
class ChainScheduler {
 public:
  using Callback = std::function<void(std::size_t point)>;
  ChainScheduler(const SweepSpec& s, const std::vector<PointPlan>& plans, ExecOptions o, std::size_t capacity,
                 std::vector<PointResult>& results, Callback on_start, Callback on_done);
  void add(std::size_t chain);
  bool has_room() const { return active_.size() + queued_.size() < capacity_; }
  // Chains queued or running (after a stop: only the running ones count).
  bool busy() const;
  // Returns true when something happened (a start, an end).
  bool poll();
  void terminate_all() { pool_.terminate_all(); }

 private:
  // A run of positions [pos, end) of one chain; the whole chain until it forks.
  struct Active {
    std::size_t chain, pos, end;  // pos: next position in the chain's order
    long running = -1;            // the point running now
  };
  void fork_if_due(Active& a);  // once the start point has ended: the branch above it queued
  long next_point(Active& a);  // -1: the chain is done
  const SweepSpec& s_;
  std::vector<std::vector<std::size_t>> chains_;  // s.chains, or one chain per point when it has none
  std::vector<std::size_t> forks_;                // s.chain_forks, or none
  const std::vector<PointPlan>& plans_;
  std::size_t capacity_;
  std::vector<PointResult>& results_;
  Callback on_start_, on_done_;
  ProcessPool pool_;
  std::deque<Active> queued_;
  std::vector<Active> active_;
};

// The chains (s.chains, or one per point when it has none) that have a point to run or resume.
std::vector<std::size_t> chains_with_work(const SweepSpec& s, const std::vector<PointPlan>& plans);
const std::vector<std::vector<std::size_t>> chains_of(const SweepSpec& s);

}  // namespace chute
