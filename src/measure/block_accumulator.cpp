#include "measure/block_accumulator.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace chute {

void ProfileSums::add(const ProfileSums& o, double sign) {
  if (channels == 0) channels = o.channels;
  if (o.nbins > nbins) {
    nbins = o.nbins;
    bins.resize(static_cast<std::size_t>(nbins) * channels, 0.0);
  }
  for (std::size_t q = 0; q < o.bins.size(); ++q) bins[q] += sign * o.bins[q];
  if (globals.size() < o.globals.size()) globals.resize(o.globals.size(), 0.0);
  for (std::size_t q = 0; q < o.globals.size(); ++q) globals[q] += sign * o.globals[q];
  samples += static_cast<std::int64_t>(sign) * o.samples;
}

BlockAccumulator::BlockAccumulator(int channels, int max_blocks, std::int64_t first_chunk)
    : channels_(channels), max_blocks_(std::max(2, max_blocks)), chunk_len_(std::max<std::int64_t>(1, first_chunk)) {}

void BlockAccumulator::add(const ProfileSample& s, double t, const EnergyTally& tally) {
  if (chunks_.empty() || chunks_.back().sums.samples >= chunk_len_) {
    if (static_cast<int>(chunks_.size()) >= 2 * max_blocks_) merge_pairs();
    if (chunks_.empty() || chunks_.back().sums.samples >= chunk_len_) {
      Chunk c;
      c.t_first = t;
      c.tally_first = tally;
      c.sums.channels = channels_;
      c.sums.globals.assign(glob::Count, 0.0);
      chunks_.push_back(std::move(c));
    }
  }
  Chunk& c = chunks_.back();
  ProfileSums& p = c.sums;
  if (s.nbins > p.nbins) {
    p.nbins = s.nbins;
    p.bins.resize(static_cast<std::size_t>(p.nbins) * channels_, 0.0);
  }
  for (std::size_t q = 0; q < s.bins.size(); ++q) p.bins[q] += s.bins[q];
  for (int q = 0; q < glob::Count; ++q) p.globals[q] += s.globals[q];
  ++p.samples;
  c.t_last = t;
  c.tally_last = tally;
}

void BlockAccumulator::merge_pairs() {
  std::vector<Chunk> merged;
  for (std::size_t k = 0; k + 1 < chunks_.size(); k += 2) {
    Chunk c = chunks_[k];
    c.sums.add(chunks_[k + 1].sums);
    c.t_last = chunks_[k + 1].t_last;
    c.tally_last = chunks_[k + 1].tally_last;
    merged.push_back(std::move(c));
  }
  if (chunks_.size() % 2) merged.push_back(chunks_.back());
  chunks_.swap(merged);
  chunk_len_ *= 2;
}

std::int64_t BlockAccumulator::samples() const {
  std::int64_t n = 0;
  for (const auto& c : chunks_) n += c.sums.samples;
  return n;
}

std::size_t BlockAccumulator::first_chunk_from(double t) const {
  for (std::size_t k = 0; k < chunks_.size(); ++k)
    if (chunks_[k].t_first >= t) return k;
  return chunks_.size();
}

ProfileSums BlockAccumulator::total(std::size_t from) const {
  ProfileSums s;
  s.channels = channels_;
  s.globals.assign(glob::Count, 0.0);
  for (std::size_t k = from; k < chunks_.size(); ++k) s.add(chunks_[k].sums);
  return s;
}

// Checkpoint layout: one vector of chunk headers (times, tallies, samples, nbins) and one of
// all chunk sums concatenated.
void BlockAccumulator::save(Archive& a, const std::string& p) const {
  std::vector<double> head{double(channels_), double(max_blocks_), double(chunk_len_),
                           double(chunks_.size())};
  std::vector<double> data;
  for (const auto& c : chunks_) {
    for (const EnergyTally* e : {&c.tally_first, &c.tally_last})
      head.insert(head.end(), {e->gravity_work, e->diss_normal, e->diss_tangential, e->diss_sliding});
    head.insert(head.end(), {c.t_first, c.t_last, double(c.sums.samples), double(c.sums.nbins)});
    data.insert(data.end(), c.sums.bins.begin(), c.sums.bins.end());
    data.insert(data.end(), c.sums.globals.begin(), c.sums.globals.end());
  }
  a.put(p + "chunk_head", head);
  a.put(p + "chunk_data", data);
}

void BlockAccumulator::load(const Archive& a, const std::string& p) {
  const auto head = a.get(p + "chunk_head");
  const auto data = a.get(p + "chunk_data");
  if (head.size() < 4) throw std::runtime_error("profile checkpoint: chunk header too short");
  if (int(head[0]) != channels_)
    throw std::runtime_error("profile checkpoint: " + std::to_string(int(head[0])) +
                             " channels per bin, this run uses " + std::to_string(channels_));
  max_blocks_ = int(head[1]);
  chunk_len_ = std::int64_t(head[2]);
  const std::size_t n = std::size_t(head[3]);
  if (head.size() != 4 + 12 * n) throw std::runtime_error("profile checkpoint: bad chunk header");
  chunks_.assign(n, Chunk{});
  std::size_t h = 4, d = 0;
  for (auto& c : chunks_) {
    for (EnergyTally* e : {&c.tally_first, &c.tally_last}) {
      e->gravity_work = head[h++];
      e->diss_normal = head[h++];
      e->diss_tangential = head[h++];
      e->diss_sliding = head[h++];
    }
    c.t_first = head[h++];
    c.t_last = head[h++];
    c.sums.samples = std::int64_t(head[h++]);
    c.sums.nbins = int(head[h++]);
    c.sums.channels = channels_;
    const std::size_t nb = std::size_t(c.sums.nbins) * channels_;
    if (d + nb + glob::Count > data.size()) throw std::runtime_error("profile checkpoint: chunk data too short");
    c.sums.bins.assign(data.begin() + d, data.begin() + d + nb);
    d += nb;
    c.sums.globals.assign(data.begin() + d, data.begin() + d + glob::Count);
    d += glob::Count;
  }
  if (d != data.size()) throw std::runtime_error("profile checkpoint: chunk data too long");
}

Estimate jackknife(const std::vector<Chunk>& chunks, std::size_t from,
                   const std::function<std::vector<double>(const ProfileSums&)>& estimate) {
  ProfileSums all;
  all.globals.assign(glob::Count, 0.0);
  for (std::size_t k = from; k < chunks.size(); ++k) all.add(chunks[k].sums);
  Estimate e;
  e.value = estimate(all);
  const std::size_t n = e.value.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  e.error.assign(n, nan);
  const std::size_t m = chunks.size() > from ? chunks.size() - from : 0;
  if (m < 2) return e;
  std::vector<std::vector<double>> loo;
  loo.reserve(m);
  for (std::size_t k = from; k < chunks.size(); ++k) {
    // Summed afresh (not all minus one) so that empty bins stay exactly empty; sized like
    // `all` so every estimate has the same layout.
    ProfileSums s;
    s.channels = all.channels;
    s.nbins = all.nbins;
    s.bins.assign(all.bins.size(), 0.0);
    s.globals.assign(glob::Count, 0.0);
    for (std::size_t q = from; q < chunks.size(); ++q)
      if (q != k) s.add(chunks[q].sums);
    auto v = estimate(s);
    v.resize(n, nan);
    loo.push_back(std::move(v));
  }
  for (std::size_t q = 0; q < n; ++q) {
    if (!std::isfinite(e.value[q])) continue;
    double mean = 0;
    bool ok = true;
    for (const auto& v : loo) {
      if (!std::isfinite(v[q])) { ok = false; break; }
      mean += v[q];
    }
    if (!ok) continue;
    mean /= double(m);
    double ss = 0;
    for (const auto& v : loo) ss += (v[q] - mean) * (v[q] - mean);
    e.error[q] = std::sqrt(ss * double(m - 1) / double(m));
  }
  return e;
}

ChunkTrend chunk_trend(const std::vector<Chunk>& chunks, std::size_t from,
                  const std::function<std::vector<double>(const ProfileSums&)>& estimate) {
  ChunkTrend tr;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> t;
  std::vector<std::vector<double>> y;
  for (std::size_t k = from; k < chunks.size(); ++k) {
    t.push_back(0.5 * (chunks[k].t_first + chunks[k].t_last));
    y.push_back(estimate(chunks[k].sums));
  }
  const std::size_t n = y.empty() ? 0 : y.front().size(), m = t.size();
  tr.slope.assign(n, nan);
  tr.error.assign(n, nan);
  if (m < 3) return tr;
  double tm = 0;
  for (double x : t) tm += x / double(m);
  double stt = 0;
  for (double x : t) stt += (x - tm) * (x - tm);
  if (!(stt > 0)) return tr;
  for (std::size_t q = 0; q < n; ++q) {
    double ym = 0;
    bool ok = true;
    for (const auto& v : y) {
      if (v.size() <= q || !std::isfinite(v[q])) { ok = false; break; }
      ym += v[q] / double(m);
    }
    if (!ok) continue;
    double sty = 0;
    for (std::size_t k = 0; k < m; ++k) sty += (t[k] - tm) * (y[k][q] - ym);
    const double b = sty / stt;
    double rss = 0;
    for (std::size_t k = 0; k < m; ++k) {
      const double r = y[k][q] - ym - b * (t[k] - tm);
      rss += r * r;
    }
    tr.slope[q] = b;
    tr.error[q] = std::sqrt(rss / double(m - 2) / stt);
  }
  return tr;
}

}  // namespace chute
