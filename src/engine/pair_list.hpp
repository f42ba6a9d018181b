#pragma once
// Verlet pair list built from a cell grid, carrying each contact's history with it.
// Pairs are stored once (i < j, CSR over i). The list is rebuilt when a grain has moved more
// than half the skin; history of touching pairs is carried over by grain id, so it survives
// rebuilds, spatial re-sorting and periodic wraps.
#include <cstdint>
#include <exception>
#include <functional>
#include <utility>
#include <vector>

#include "engine/box.hpp"
#include "engine/grains.hpp"

namespace chute {

struct PairList {
  std::vector<std::int32_t> start;        // size N+1: pairs of i are [start[i], start[i+1])
  std::vector<std::int32_t> j;            // partner index
  std::vector<std::int8_t> sx, sy;        // periodic image of j: x_j + (sx lx, sy ly, 0)
  std::vector<double> history;            // history_size doubles per pair
  std::vector<std::uint8_t> touching;     // overlapping at the last force evaluation
  std::vector<std::uint8_t> sliding;      // Coulomb limit reached at the last evaluation
  int history_size = 0;

  std::size_t size() const { return j.size(); }
  double* hist(std::size_t p) { return history_size ? &history[p * history_size] : nullptr; }
  void set_history_size(int hs);  // resizes history, keeping what fits (zeros otherwise)
};

struct NeighborOptions {
  double skin = 0.2;       // in d
  bool sort = true;        // reorder grains by cell at each rebuild (memory locality)
  int threads = 1;
};

// How the threads of a team that is already running meet: every thread calls it, and none
// returns before all have called it (the step loop's barrier).
using TeamMeet = std::function<void()>;

// Builds and maintains a PairList. Holds the cell grid and the positions at the last build.
// A build runs in phases: the grid and the re-sort of the grains (one thread), the scan for
// candidate pairs (each thread a range of grains, into its own buffer), the join of those
// buffers in grain order, and the hand-over of the touching pairs' history. The list depends on
// neither the thread count nor which thread ran which phase.
class NeighborBuilder {
 public:
  explicit NeighborBuilder(NeighborOptions opt) : opt_(opt) {}

  // Wraps positions, optionally re-sorts grains, rebuilds the list (carrying history), in
  // parallel regions of its own.
  void build(Grains& g, const Box& box, PairList& list);
  // The same build by a running team of options().threads threads, each calling with its id
  // (the step loop's, so that a rebuild wakes no thread). A failure (a grain escaped, a
  // non-finite position) is not thrown here: every thread returns false, and take_error()
  // gives it to the caller once the team has ended.
  bool build_in_team(int tid, Grains& g, const Box& box, PairList& list, const TeamMeet& meet);
  std::exception_ptr take_error() { return std::exchange(error_, nullptr); }
  // True when a flowing grain of [b, e) has moved more than skin/2 since the last build (and
  // before the first build).
  bool moved_past_half_skin(const Grains& g, std::size_t b, std::size_t e) const;
  double max_displacement(const Grains& g) const;  // of a flowing grain since the last build
  std::int64_t builds() const { return builds_; }
  const NeighborOptions& options() const { return opt_; }
  const std::vector<Vec3>& x_at_build() const { return x_at_build_; }
  std::size_t memory_bytes() const;  // cell grid, order, the previous list
  void restore(std::vector<Vec3> x_at_build, std::int64_t builds) {
    x_at_build_ = std::move(x_at_build);
    builds_ = builds;
  }

 private:
  struct OldList {  // the previous list, read while the new one takes over its history
    std::vector<std::int32_t> start, j;
    std::vector<std::uint8_t> touching, sliding;
    std::vector<double> history;
  };
  struct Candidates {  // one thread's pairs of a build, before they are joined
    std::vector<std::int32_t> j;
    std::vector<std::int8_t> sx, sy;
    std::size_t count = 0;
  };
  struct Grid {  // the cell grid of the build in progress (z slowest)
    int ncx = 1, ncy = 1, ncz = 1;
    double cut = 0, zmin = 0, csx = 0, csy = 0;
    std::size_t ncells = 0;
    bool have_old = false;  // the list holds a previous build whose history carries over
  };
  // The phases, in order (one thread: grid, offsets; every thread of `threads`: the others).
  void make_grid(Grains& g, const Box& box, PairList& list);  // wrap, grid, sort, keep the old list
  void scan(int tid, int threads, const Grains& g, const Box& box, PairList& list);
  void join_offsets(int threads, PairList& list);
  void join(int tid, int threads, const Grains& g, PairList& list);
  void carry_history(int tid, int threads, PairList& list) const;

  NeighborOptions opt_;
  std::vector<Vec3> x_at_build_;
  std::vector<std::int32_t> cell_of_, cell_start_, order_, inv_, fill_;
  Grid grid_;
  OldList old_;
  std::vector<Candidates> tbuf_;
  std::int64_t builds_ = 0;
  std::exception_ptr error_;
};

// Brute-force reference: every pair (i<j) within r_i + r_j + skin under minimum image.
// O(N²), for tests only.
std::vector<std::pair<std::int32_t, std::int32_t>> brute_force_pairs(const Grains& g,
                                                                     const Box& box, double skin);

}  // namespace chute
