#include "engine/pair_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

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

bool NeighborBuilder::needs_rebuild(const Grains& g) const {
  if (x_at_build_.size() != g.size()) return true;
  const double lim2 = 0.25 * opt_.skin * opt_.skin;
  const std::size_t n = g.size();
  int flag = 0;
#pragma omp parallel for num_threads(opt_.threads) reduction(| : flag) schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (!g.fixed[i] && (g.x[i] - x_at_build_[i]).squaredNorm() > lim2) flag = 1;
  return flag != 0;
}

void NeighborBuilder::build(Grains& g, const Box& box, PairList& list) {
  const std::size_t n = g.size();
  const int hs = list.history_size;
  // The old list stays readable (by old index) until the new one carries its history over;
  // swapping keeps both sets of buffers allocated from one build to the next.
  const bool have_old = list.start.size() == n + 1 && list.history.size() == list.j.size() * hs;
  old_.start.swap(list.start);
  old_.j.swap(list.j);
  old_.touching.swap(list.touching);
  old_.sliding.swap(list.sliding);
  old_.history.swap(list.history);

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
  const double cut = 2.0 * rmax + opt_.skin;
  const int ncx = std::max(1, static_cast<int>(box.lx / cut));
  const int ncy = std::max(1, static_cast<int>(box.ly / cut));
  if (ncx < 3 || ncy < 3)
    throw std::runtime_error("box (" + std::to_string(box.lx) + " x " + std::to_string(box.ly) +
                             ") is smaller than three neighbour cells of " + std::to_string(cut));
  const int ncz = static_cast<int>((zmax - zmin) / cut) + 1;
  const double ncells_d = double(ncx) * ncy * ncz;
  if (ncells_d > 64.0 * double(n) + 1e6)
    throw std::runtime_error("grains spread over " + std::to_string(zmax - zmin) +
                             " d in z: a grain has escaped far from the flow");
  const double csx = box.lx / ncx, csy = box.ly / ncy;
  const std::size_t ncells = static_cast<std::size_t>(ncells_d);
  auto cell_index = [&](const Vec3& p) {
    int cx = std::min(ncx - 1, static_cast<int>(p.x() / csx));
    int cy = std::min(ncy - 1, static_cast<int>(p.y() / csy));
    int cz = std::min(ncz - 1, static_cast<int>((p.z() - zmin) / cut));
    return (static_cast<std::size_t>(cz) * ncy + cy) * ncx + cx;
  };

  // Counting sort of grains by cell: order_ lists grain indices cell by cell.
  cell_of_.resize(n);
  cell_start_.assign(ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of_[i] = static_cast<std::int32_t>(cell_index(g.x[i]));
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  order_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill_[cell_of_[i]]++] = static_cast<std::int32_t>(i);
  // perm_[new index] = old index (the identity without sorting).
  perm_.resize(n);
  if (opt_.sort) {
    g.permute(order_);
    for (std::size_t k = 0; k < n; ++k) {
      perm_[k] = order_[k];
      order_[k] = static_cast<std::int32_t>(k);
      cell_of_[k] = static_cast<std::int32_t>(cell_index(g.x[k]));
    }
  } else {
    for (std::size_t k = 0; k < n; ++k) perm_[k] = static_cast<std::int32_t>(k);
  }
  const bool sorted = opt_.sort;

  // Pairs (i, j > i) within r_i + r_j + skin. Sorted grains lie cell by cell, so cells before
  // i's own hold only lower indices and are skipped whole. Two passes (count, fill), each
  // parallel over i, so the list does not depend on the thread count.
  auto visit = [&](std::size_t i, auto&& emit) {
    const auto c = static_cast<std::size_t>(cell_of_[i]);
    const int cx = static_cast<int>(c % ncx), cy = static_cast<int>((c / ncx) % ncy),
              cz = static_cast<int>(c / (static_cast<std::size_t>(ncx) * ncy));
    const Vec3 xi = g.x[i];
    const double ri = g.r[i] + opt_.skin;
    const bool fi = g.fixed[i];
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = cz + dz;
      if (z < 0 || z >= ncz) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        int y = cy + dy, sy = 0;
        if (y < 0) { y += ncy; sy = -1; } else if (y >= ncy) { y -= ncy; sy = 1; }
        for (int dx = -1; dx <= 1; ++dx) {
          int x = cx + dx, sx = 0;
          if (x < 0) { x += ncx; sx = -1; } else if (x >= ncx) { x -= ncx; sx = 1; }
          const std::size_t cc = (static_cast<std::size_t>(z) * ncy + y) * ncx + x;
          if (sorted && cc < c) continue;
          std::int32_t q = cell_start_[cc];
          const std::int32_t qe = cell_start_[cc + 1];
          if (sorted && cc == c) q = static_cast<std::int32_t>(i) + 1;
          const double ox = xi.x() - sx * box.lx, oy = xi.y() - sy * box.ly, oz = xi.z();
          for (; q < qe; ++q) {
            const auto jj = order_[q];
            if (!sorted && static_cast<std::size_t>(jj) <= i) continue;
            if (fi && g.fixed[jj]) continue;
            const double ddx = ox - g.x[jj].x(), ddy = oy - g.x[jj].y(), ddz = oz - g.x[jj].z();
            const double rc = ri + g.r[jj];
            if (ddx * ddx + ddy * ddy + ddz * ddz < rc * rc) emit(jj, sx, sy);
          }
        }
      }
    }
  };
  list.start.resize(n + 1);
  list.start[0] = 0;
#pragma omp parallel for num_threads(opt_.threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::int32_t cnt = 0;
    visit(i, [&](std::int32_t, int, int) { ++cnt; });
    list.start[i + 1] = cnt;
  }
  for (std::size_t i = 0; i < n; ++i) list.start[i + 1] += list.start[i];
  const std::size_t np = list.start[n];
  list.j.resize(np);
  list.sx.resize(np);
  list.sy.resize(np);
  list.touching.assign(np, 0);
  list.sliding.assign(np, 0);
  list.history.assign(np * hs, 0.0);
#pragma omp parallel for num_threads(opt_.threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    auto p = list.start[i];
    visit(i, [&](std::int32_t jj, int sx, int sy) {
      list.j[p] = jj;
      list.sx[p] = static_cast<std::int8_t>(sx);
      list.sy[p] = static_cast<std::int8_t>(sy);
      // A pair touching before the rebuild keeps its history: the old list holds it under
      // the lower old index, oriented from that grain to the other.
      if (have_old) {
        const std::int32_t a = perm_[i], b = perm_[jj];
        const std::int32_t lo = std::min(a, b), hi = std::max(a, b);
        for (auto q = old_.start[lo]; q < old_.start[lo + 1]; ++q)
          if (old_.j[q] == hi) {
            if (old_.touching[q]) {
              list.touching[p] = 1;
              list.sliding[p] = old_.sliding[q];
              const double sign = (a == lo) ? 1.0 : -1.0;
              for (int k = 0; k < hs; ++k) list.history[p * hs + k] = sign * old_.history[q * hs + k];
            }
            break;
          }
      }
      ++p;
    });
  }
  x_at_build_ = g.x;
  ++builds_;
}

std::size_t NeighborBuilder::memory_bytes() const {
  return x_at_build_.capacity() * sizeof(Vec3) +
         (cell_of_.capacity() + cell_start_.capacity() + order_.capacity() + perm_.capacity() + fill_.capacity()) * 4 +
         (old_.start.capacity() + old_.j.capacity()) * 4 + (old_.touching.capacity() + old_.sliding.capacity()) +
         old_.history.capacity() * sizeof(double);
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
