#pragma once
// Time averaging with block errors in bounded memory. Samples are summed into consecutive
// chunks of equal length; when there are 2 × max_blocks chunks, neighbours are merged and the
// chunk length doubles. Chunks remember their time span and the energy tallies at their first
// and last sample, so an averaging window can start at any chunk boundary (e.g. at the steady
// onset found afterwards). Errors come from a jackknife over the chunks of the window.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "measure/snapshot.hpp"
#include "measure/observer.hpp"
#include "measure/profile_channels.hpp"

namespace chute {

// Totals of the raw sums over a set of samples.
struct ProfileSums {
  std::int64_t samples = 0;
  int channels = 0;
  int nbins = 0;
  std::vector<double> bins;     // nbins × channels, bin-major
  std::vector<double> globals;  // glob::Count
  double bin(int k, int c) const { return bins[static_cast<std::size_t>(k) * channels + c]; }
  void add(const ProfileSums& o, double sign = 1.0);  // grows to o's bins
};

struct Chunk {
  double t_first = 0, t_last = 0;
  EnergyTally tally_first, tally_last;
  ProfileSums sums;
};

class BlockAccumulator {
 public:
  // first_chunk: samples per chunk before any merging (so blocks span a minimum time).
  BlockAccumulator(int channels = 0, int max_blocks = 16, std::int64_t first_chunk = 1);
  void add(const ProfileSample& s, double t, const EnergyTally& tally);

  std::int64_t samples() const;
  const std::vector<Chunk>& chunks() const { return chunks_; }
  // Index of the first chunk starting at or after t (chunks().size() if none).
  std::size_t first_chunk_from(double t) const;
  ProfileSums total(std::size_t from_chunk = 0) const;

  void save(Archive& a, const std::string& prefix) const;
  void load(const Archive& a, const std::string& prefix);

 private:
  void merge_pairs();
  int channels_, max_blocks_;
  std::int64_t chunk_len_;
  std::vector<Chunk> chunks_;
};

// Value and jackknife standard error of every output of `estimate`, leaving out one chunk at
// a time. Outputs that are not finite in the full estimate keep a NaN error; with fewer than
// two chunks all errors are NaN.
struct Estimate {
  std::vector<double> value, error;
};
Estimate jackknife(const std::vector<Chunk>& chunks, std::size_t from_chunk,
                   const std::function<std::vector<double>(const ProfileSums&)>& estimate);

// The linear trend of every output of `estimate` across a window: each chunk's own estimate
// against the chunk's mid-time, fitted with a straight line (equal weights: chunks of a window
// are equally long but for the newest). slope per unit time and its standard error from the
// scatter about the line, as if the chunks were independent (so, like the jackknife, honest
// only with chunks longer than the correlation time). NaN with fewer than three chunks or where
// a chunk's estimate is not finite. A steady window has a slope within a few errors of zero; a
// flow still creeping towards its plateau does not (docs/measurements.md, "Drift").
struct ChunkTrend {
  std::vector<double> slope, error;
};
ChunkTrend chunk_trend(const std::vector<Chunk>& chunks, std::size_t from_chunk,
                  const std::function<std::vector<double>(const ProfileSums&)>& estimate);

}  // namespace chute
