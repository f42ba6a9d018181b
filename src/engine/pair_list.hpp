#pragma once
// Verlet pair list built from a cell grid, carrying each contact's history with it.
// Pairs are stored once (i < j, CSR over i). The list is rebuilt when a grain has moved more
// than half the skin; history of touching pairs is carried over by grain id, so it survives
// rebuilds, spatial re-sorting and periodic wraps.
#include <cstdint>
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

// Builds and maintains a PairList. Holds the cell grid and the positions at the last build.
class NeighborBuilder {
 public:
  explicit NeighborBuilder(NeighborOptions opt) : opt_(opt) {}

  // Wraps positions, optionally re-sorts grains, rebuilds the list (carrying history).
  void build(Grains& g, const Box& box, PairList& list);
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
  NeighborOptions opt_;
  std::vector<Vec3> x_at_build_;
  std::vector<std::int32_t> cell_of_, cell_start_, order_, inv_, fill_;
  OldList old_;
  std::vector<Candidates> tbuf_;
  std::int64_t builds_ = 0;
};

// Brute-force reference: every pair (i<j) within r_i + r_j + skin under minimum image.
// O(N²), for tests only.
std::vector<std::pair<std::int32_t, std::int32_t>> brute_force_pairs(const Grains& g,
                                                                     const Box& box, double skin);

}  // namespace chute
