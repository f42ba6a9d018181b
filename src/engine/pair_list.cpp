#include "engine/pair_list.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include <omp.h>

#include "engine/touch_test.hpp"  // CHUTE_TOUCH_AVX512: the AVX-512 subset the packed scan uses

namespace chute {

void PairList::set_history_size(int hs) {
  if (hs == history_size) return;
  std::vector<double> h(size() * hs, 0.0);
  const int keep = std::min(hs, history_size);
  for (std::size_t p = 0; p < size(); ++p)
    for (int k = 0; k < keep; ++k) h[p * hs + k] = history[p * history_size + k];
  history.swap(h);
  history_size = hs;
}

double NeighborBuilder::max_displacement(const Grains& g) const {
  if (x_at_build_.size() != g.size()) return 1e300;
  double m2 = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (!g.fixed[i]) m2 = std::max(m2, (g.x[i] - x_at_build_[i]).squaredNorm());
  return std::sqrt(m2);
}

bool NeighborBuilder::moved_past_half_skin(const Grains& g, std::size_t b, std::size_t e) const {
  if (x_at_build_.size() != g.size()) return true;
  const double lim2 = 0.25 * opt_.skin * opt_.skin;
  bool m = false;
  for (std::size_t i = b; i < e; ++i) m |= !g.fixed[i] && (g.x[i] - x_at_build_[i]).squaredNorm() > lim2;
  return m;
}

// Wraps positions into the box, lays the cell grid over the grains' extent, sorts the grains by
// cell (re-ordering them when opt_.sort) and keeps the old list readable (by old index) until
// the new one has taken over its history.
void NeighborBuilder::make_grid(Grains& g, const Box& box, PairList& list) {
  const std::size_t n = g.size();
  // (Tested apart: min and max pass a NaN by, and a NaN cell index writes out of bounds.)
  bool finite = true;
  for (std::size_t i = 0; i < n; ++i) finite &= std::isfinite(g.x[i].x()) & std::isfinite(g.x[i].y()) & std::isfinite(g.x[i].z());
  if (!finite) throw std::runtime_error("non-finite grain position while building the neighbour list");
  double rmax = 0.0, zmin = 1e300, zmax = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    g.image_x[i] += Box::wrap(g.x[i].x(), box.lx);
    g.image_y[i] += Box::wrap(g.x[i].y(), box.ly);
    rmax = std::max(rmax, g.r[i]);
    zmin = std::min(zmin, g.x[i].z());
    zmax = std::max(zmax, g.x[i].z());
  }
  if (n == 0) zmin = zmax = 0.0;
  if (!std::isfinite(zmin) || !std::isfinite(zmax))
    throw std::runtime_error("non-finite grain position while building the neighbour list");
  Grid& G = grid_;
  G.cut = 2.0 * rmax + opt_.skin;
  G.zmin = zmin;
  G.ncx = std::max(1, static_cast<int>(box.lx / G.cut));
  G.ncy = std::max(1, static_cast<int>(box.ly / G.cut));
  if (G.ncx < 3 || G.ncy < 3)
    throw std::runtime_error("box (" + std::to_string(box.lx) + " x " + std::to_string(box.ly) +
                             ") is smaller than three neighbour cells of " + std::to_string(G.cut));
  G.ncz = static_cast<int>((zmax - zmin) / G.cut) + 1;
  const double ncells_d = double(G.ncx) * G.ncy * G.ncz;
  if (ncells_d > 64.0 * double(n) + 1e6)
    throw std::runtime_error("grains spread over " + std::to_string(zmax - zmin) +
                             " d in z: a grain has escaped far from the flow");

  // Swapping keeps both sets of buffers allocated from one build to the next.
  G.have_old = list.start.size() == n + 1 && list.history.size() == list.j.size() * list.history_size;
  old_.start.swap(list.start);
  old_.j.swap(list.j);
  old_.touching.swap(list.touching);
  old_.sliding.swap(list.sliding);
  old_.history.swap(list.history);

  G.csx = box.lx / G.ncx;
  G.csy = box.ly / G.ncy;
  G.ncells = static_cast<std::size_t>(ncells_d);
  auto cell_index = [&](const Vec3& p) {
    int cx = std::min(G.ncx - 1, static_cast<int>(p.x() / G.csx));
    int cy = std::min(G.ncy - 1, static_cast<int>(p.y() / G.csy));
    int cz = std::min(G.ncz - 1, static_cast<int>((p.z() - G.zmin) / G.cut));
    return (static_cast<std::size_t>(cz) * G.ncy + cy) * G.ncx + cx;
  };
  // Counting sort of grains by cell: order_ lists grain indices cell by cell.
  cell_of_.resize(n);
  cell_start_.assign(G.ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of_[i] = static_cast<std::int32_t>(cell_index(g.x[i]));
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < G.ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  order_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill_[cell_of_[i]]++] = static_cast<std::int32_t>(i);
  // inv_[old index] = new index (the identity without sorting): how the old list's history
  // finds its pairs in the new one.
  inv_.resize(n);
  if (opt_.sort) {
    g.permute(order_);
    for (std::size_t k = 0; k < n; ++k) {
      inv_[order_[k]] = static_cast<std::int32_t>(k);
      order_[k] = static_cast<std::int32_t>(k);
    }
    for (std::size_t c = 0; c < G.ncells; ++c)  // grains of cell c now sit in [CS[c], CS[c + 1])
      std::fill(cell_of_.begin() + cell_start_[c], cell_of_.begin() + cell_start_[c + 1], static_cast<std::int32_t>(c));
  } else {
    for (std::size_t k = 0; k < n; ++k) inv_[k] = static_cast<std::int32_t>(k);
  }
  list.start.resize(n + 1);
  list.start[0] = 0;
}

// Pairs (i, j > i) within r_i + r_j + skin of the grains [n t / nthreads, n (t + 1) / nthreads), into the
// thread's buffer; list.start[i + 1] holds the count of row i until join_offsets. The stencil
// is walked row by row (three cells along x; contiguous in memory once sorted), and rows or
// cells holding only lower indices are skipped whole. Candidates are kept without a
// data-dependent branch.
void NeighborBuilder::scan(int tid, int threads, const Grains& g, const Box& box, PairList& list) {
  const std::size_t n = g.size();
  const Grid& G = grid_;
  const int ncx = G.ncx, ncy = G.ncy, ncz = G.ncz;
  const bool sorted = opt_.sort;
  const Vec3* X = g.x.data();
  const double* R = g.r.data();
  const std::uint8_t* FIX = g.fixed.data();
  const std::int32_t* CS = cell_start_.data();
  const std::int32_t* ORD = order_.data();
  const std::size_t b = n * tid / threads, e = n * (tid + 1) / threads;
  Candidates& B = tbuf_[tid];
  std::size_t m = 0;
  auto scan_cells = [&](std::size_t i, std::int32_t q, std::int32_t qe, int sx, int sy) {
    if (q >= qe) return;
    if (B.j.size() < m + static_cast<std::size_t>(qe - q) + 8) {  // (+8: whole-vector stores)
      const std::size_t want = std::max<std::size_t>(2 * B.j.size(), m + (qe - q) + 1024);
      B.j.resize(want);
      B.sx.resize(want);
      B.sy.resize(want);
    }
    const double ox = X[i].x() - sx * box.lx, oy = X[i].y() - sy * box.ly, oz = X[i].z();
    const double ri = R[i] + opt_.skin;
    const bool fi = FIX[i];
#if defined(CHUTE_TOUCH_AVX512)
    if (sorted) {  // candidates q.. are contiguous: eight at a time, the last ones masked
      const __m512d vx = _mm512_set1_pd(ox), vy = _mm512_set1_pd(oy), vz = _mm512_set1_pd(oz),
                    vr = _mm512_set1_pd(ri), zero = _mm512_setzero_pd();
      const __m256i stride = _mm256_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21), lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
      for (; q < qe; q += 8) {
        const __mmask8 lm = static_cast<__mmask8>(0xFFu >> (8 - std::min<std::int32_t>(8, qe - q)));
        const double* xq = X[q].data();
        const __m512d dx = _mm512_sub_pd(vx, _mm512_mask_i32gather_pd(zero, lm, stride, xq, 8));
        const __m512d dy = _mm512_sub_pd(vy, _mm512_mask_i32gather_pd(zero, lm, stride, xq + 1, 8));
        const __m512d dz = _mm512_sub_pd(vz, _mm512_mask_i32gather_pd(zero, lm, stride, xq + 2, 8));
        const __m512d rc = _mm512_add_pd(vr, _mm512_maskz_loadu_pd(lm, R + q));
        const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
        unsigned ok = _mm512_mask_cmp_pd_mask(lm, d2, _mm512_mul_pd(rc, rc), _CMP_LT_OQ);
        if (fi) {  // two frozen grains never interact
          const __m128i f = _mm_maskz_loadu_epi8(lm, FIX + q);
          ok &= ~static_cast<unsigned>(_mm_test_epi8_mask(f, f));
        }
        const __m256i qv = _mm256_add_epi32(_mm256_set1_epi32(q), lane);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(B.j.data() + m),
                            _mm256_maskz_compress_epi32(static_cast<__mmask8>(ok), qv));
        std::memset(B.sx.data() + m, static_cast<std::int8_t>(sx), 8);
        std::memset(B.sy.data() + m, static_cast<std::int8_t>(sy), 8);
        m += static_cast<std::size_t>(__builtin_popcount(ok));
      }
      return;
    }
#endif
    for (; q < qe; ++q) {
      const std::int32_t jj = sorted ? q : ORD[q];
      const double dx = ox - X[jj].x(), dy = oy - X[jj].y(), dz = oz - X[jj].z();
      const double rc = ri + R[jj];
      const bool ok = (dx * dx + dy * dy + dz * dz < rc * rc) & !(fi & (FIX[jj] != 0)) &
                      (sorted || static_cast<std::size_t>(jj) > i);
      B.j[m] = jj;
      B.sx[m] = static_cast<std::int8_t>(sx);
      B.sy[m] = static_cast<std::int8_t>(sy);
      m += ok;
    }
  };
  for (std::size_t i = b; i < e; ++i) {
    const std::size_t m0 = m;
    const auto c = static_cast<std::size_t>(cell_of_[i]);
    const int cx = static_cast<int>(c % ncx), cy = static_cast<int>((c / ncx) % ncy),
              cz = static_cast<int>(c / (static_cast<std::size_t>(ncx) * ncy));
    const std::size_t own_row = c - cx;
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = cz + dz;
      if (z < 0 || z >= ncz) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        int y = cy + dy, sy = 0;
        if (y < 0) { y += ncy; sy = -1; } else if (y >= ncy) { y -= ncy; sy = 1; }
        const std::size_t row = (static_cast<std::size_t>(z) * ncy + y) * ncx;
        if (sorted && row < own_row) continue;  // the whole row holds lower indices
        const bool own = row == own_row;
        if (sorted) {
          // Cells x - 1, x, x + 1 of a row are contiguous: one scan, those wrapped across
          // the periodic boundary apart, in the order x - 1, x, x + 1. In i's own row,
          // x - 1 and a wrapped x + 1 hold lower indices only.
          if (cx == 0) scan_cells(i, CS[row + ncx - 1], CS[row + ncx], -1, sy);
          const int c0 = cx > 0 ? cx - 1 : cx, c1 = cx + 1 < ncx ? cx + 1 : cx;
          scan_cells(i, own ? static_cast<std::int32_t>(i) + 1 : CS[row + c0], CS[row + c1 + 1], 0, sy);
          if (cx + 1 == ncx && !own) scan_cells(i, CS[row], CS[row + 1], 1, sy);
          continue;
        }
        // Unsorted: the three cells apart, x - 1 wrapped to the end of the row when cx = 0,
        // x + 1 to its start when cx = ncx - 1 (scan_cells keeps only partners j > i).
        if (cx > 0) scan_cells(i, CS[row + cx - 1], CS[row + cx], 0, sy);
        else scan_cells(i, CS[row + ncx - 1], CS[row + ncx], -1, sy);
        scan_cells(i, CS[row + cx], CS[row + cx + 1], 0, sy);
        if (cx + 1 < ncx) scan_cells(i, CS[row + cx + 1], CS[row + cx + 2], 0, sy);
        else scan_cells(i, CS[row], CS[row + 1], 1, sy);
      }
    }
    list.start[i + 1] = static_cast<std::int32_t>(m - m0);
  }
  B.count = m;
}

// The rows' offsets from their counts, and the list's arrays at the new length.
void NeighborBuilder::join_offsets(int threads, PairList& list) {
  const std::size_t n = list.start.size() - 1;
  for (std::size_t i = 0; i < n; ++i) list.start[i + 1] += list.start[i];
  const std::size_t np = list.start[n];
  const int hs = list.history_size;
  // (Grown by an eighth when too small, not doubled as resize would: the list's length moves
  // by a few per cent between builds.)
  auto grow = [](auto& v, std::size_t size) {
    if (size > v.capacity()) v.reserve(size + size / 8);
    v.resize(size);
  };
  grow(list.j, np);
  grow(list.sx, np);
  grow(list.sy, np);
  grow(list.touching, np);
  grow(list.sliding, np);
  grow(list.history, np * hs);
  x_at_build_.resize(n);
  (void)threads;
}

// The thread's buffer into the list at its rows' place, with no pair touching and no spring
// stretched until the old list hands over its history; and the positions of this build.
void NeighborBuilder::join(int tid, int threads, const Grains& g, PairList& list) {
  const std::size_t n = g.size();
  const int hs = list.history_size;
  const std::size_t at = list.start[n * tid / threads];
  const Candidates& B = tbuf_[tid];
  std::copy(B.j.begin(), B.j.begin() + B.count, list.j.begin() + at);
  std::copy(B.sx.begin(), B.sx.begin() + B.count, list.sx.begin() + at);
  std::copy(B.sy.begin(), B.sy.begin() + B.count, list.sy.begin() + at);
  std::fill(list.touching.begin() + at, list.touching.begin() + at + B.count, 0);
  std::fill(list.sliding.begin() + at, list.sliding.begin() + at + B.count, 0);
  std::fill(list.history.begin() + at * hs, list.history.begin() + (at + B.count) * hs, 0.0);
  std::copy(g.x.begin() + n * tid / threads, g.x.begin() + n * (tid + 1) / threads,
            x_at_build_.begin() + n * tid / threads);
}

// Pairs touching before the rebuild keep their history. The old list holds each pair under its
// lower old index, oriented from that grain to the other; the new list under the lower new
// index. Each old touching pair of the thread's old rows is looked up once (a short row search).
void NeighborBuilder::carry_history(int tid, int threads, PairList& list) const {
  if (!grid_.have_old) return;
  const int hs = list.history_size;
  const std::size_t nold = old_.start.size() - 1;
  for (std::size_t a = nold * tid / threads; a < nold * (tid + 1) / threads; ++a)
    for (auto q = old_.start[a]; q < old_.start[a + 1]; ++q) {
      if (!old_.touching[q]) continue;
      const std::int32_t na = inv_[a], nb = inv_[old_.j[q]];
      const std::int32_t lo = std::min(na, nb), hi = std::max(na, nb);
      for (auto p = list.start[lo]; p < list.start[lo + 1]; ++p)
        if (list.j[p] == hi) {
          list.touching[p] = 1;
          list.sliding[p] = old_.sliding[q];
          const double sign = (na == lo) ? 1.0 : -1.0;
          for (int k = 0; k < hs; ++k) list.history[p * hs + k] = sign * old_.history[q * hs + k];
          break;
        }
    }
}

void NeighborBuilder::build(Grains& g, const Box& box, PairList& list) {
  const int nthreads = std::max(1, opt_.threads);
  if (static_cast<int>(tbuf_.size()) < nthreads) tbuf_.resize(nthreads);
  make_grid(g, box, list);
  // (The grid and the sort serial: a parallel region costs more to wake, under a passive wait
  // policy, than these passes over the grains.)
#pragma omp parallel num_threads(nthreads)
  scan(omp_get_thread_num(), nthreads, g, box, list);
  join_offsets(nthreads, list);
#pragma omp parallel num_threads(nthreads)
  {
    const int t = omp_get_thread_num();
    join(t, nthreads, g, list);
#pragma omp barrier
    carry_history(t, nthreads, list);
  }
  ++builds_;
}

bool NeighborBuilder::build_in_team(int tid, Grains& g, const Box& box, PairList& list, const TeamMeet& meet) {
  const int nthreads = std::max(1, opt_.threads);
  if (tid == 0) {
    if (static_cast<int>(tbuf_.size()) < nthreads) tbuf_.resize(nthreads);
    try {
      make_grid(g, box, list);
    } catch (...) {
      error_ = std::current_exception();
    }
  }
  meet();
  if (error_) return false;
  scan(tid, nthreads, g, box, list);
  meet();
  if (tid == 0) join_offsets(nthreads, list);
  meet();
  join(tid, nthreads, g, list);
  meet();
  carry_history(tid, nthreads, list);
  meet();
  if (tid == 0) ++builds_;
  return true;
}

std::size_t NeighborBuilder::memory_bytes() const {
  return x_at_build_.capacity() * sizeof(Vec3) +
         (cell_of_.capacity() + cell_start_.capacity() + order_.capacity() + fill_.capacity()) * 4 +
         inv_.capacity() * 4 + (old_.start.capacity() + old_.j.capacity()) * 4 + (old_.touching.capacity() + old_.sliding.capacity()) +
         old_.history.capacity() * sizeof(double) + [&] {
           std::size_t b = 0;
           for (const auto& t : tbuf_) b += t.j.capacity() * 6;
           return b;
         }();
}

std::vector<std::pair<std::int32_t, std::int32_t>> brute_force_pairs(const Grains& g,
                                                                     const Box& box, double skin) {
  std::vector<std::pair<std::int32_t, std::int32_t>> out;
  const auto n = static_cast<std::int32_t>(g.size());
  for (std::int32_t i = 0; i < n; ++i)
    for (std::int32_t k = i + 1; k < n; ++k) {
      if (g.fixed[i] && g.fixed[k]) continue;
      const double rc = g.r[i] + g.r[k] + skin;
      if (box.min_image(g.x[i] - g.x[k]).squaredNorm() < rc * rc) out.emplace_back(i, k);
    }
  return out;
}

}  // namespace chute
