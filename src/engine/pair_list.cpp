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

namespace {
// Touching pairs of the old list, keyed by the smaller grain id, to carry history over.
struct OldContacts {
  std::vector<std::int32_t> start;      // by id
  std::vector<std::int32_t> other_id;
  std::vector<std::uint8_t> sliding;
  std::vector<double> hist;
};

OldContacts collect_old(const Grains& g, const PairList& list) {
  OldContacts oc;
  const std::size_t n = g.size();
  oc.start.assign(n + 1, 0);
  if (list.start.size() != n + 1) return oc;  // first build
  const int hs = list.history_size;
  for (std::size_t i = 0; i < n; ++i)
    for (auto p = list.start[i]; p < list.start[i + 1]; ++p)
      if (list.touching[p]) ++oc.start[std::min(g.id[i], g.id[list.j[p]]) + 1];
  for (std::size_t k = 0; k < n; ++k) oc.start[k + 1] += oc.start[k];
  const auto total = oc.start[n];
  oc.other_id.resize(total);
  oc.sliding.resize(total);
  oc.hist.resize(static_cast<std::size_t>(total) * hs);
  std::vector<std::int32_t> fill(oc.start.begin(), oc.start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (auto p = list.start[i]; p < list.start[i + 1]; ++p) {
      if (!list.touching[p]) continue;
      const auto a = g.id[i], b = g.id[list.j[p]];
      const auto lo = std::min(a, b), hi = std::max(a, b);
      const auto q = fill[lo]++;
      oc.other_id[q] = hi;
      oc.sliding[q] = list.sliding[p];
      // Stored oriented from the lower id to the higher: δ_t of lo relative to hi.
      const double sign = (a == lo) ? 1.0 : -1.0;
      for (int k = 0; k < hs; ++k) oc.hist[q * hs + k] = sign * list.history[p * hs + k];
    }
  return oc;
}
}  // namespace

void NeighborBuilder::build(Grains& g, const Box& box, PairList& list) {
  const std::size_t n = g.size();
  const int hs = list.history_size;
  // History is keyed by id, so it is collected before positions or order change.
  OldContacts old = collect_old(g, list);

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

  // Counting sort of grains by cell.
  cell_of_.resize(n);
  cell_start_.assign(ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of_[i] = static_cast<std::int32_t>(cell_index(g.x[i]));
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  order_.resize(n);
  {
    std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order_[fill[cell_of_[i]]++] = static_cast<std::int32_t>(i);
  }
  if (opt_.sort) {
    g.permute(order_);
    for (std::size_t k = 0; k < n; ++k) order_[k] = static_cast<std::int32_t>(k);
    for (std::size_t k = 0; k < n; ++k) cell_of_[k] = static_cast<std::int32_t>(cell_index(g.x[k]));
  }
  // order_ now lists grain indices cell by cell.

  // Two passes over the stencil (count, then fill), each parallel over i, so the result is
  // independent of the thread count.
  list.start.assign(n + 1, 0);
  auto visit = [&](std::size_t i, auto&& emit) {
    const auto c = static_cast<std::size_t>(cell_of_[i]);
    const int cx = static_cast<int>(c % ncx), cy = static_cast<int>((c / ncx) % ncy),
              cz = static_cast<int>(c / (static_cast<std::size_t>(ncx) * ncy));
    const Vec3 xi = g.x[i];
    const double ri = g.r[i];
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
          for (auto q = cell_start_[cc]; q < cell_start_[cc + 1]; ++q) {
            const auto jj = order_[q];
            if (static_cast<std::size_t>(jj) <= i) continue;
            if (fi && g.fixed[jj]) continue;
            const Vec3 xj(g.x[jj].x() + sx * box.lx, g.x[jj].y() + sy * box.ly, g.x[jj].z());
            const double rc = ri + g.r[jj] + opt_.skin;
            if ((xi - xj).squaredNorm() < rc * rc) emit(jj, sx, sy);
          }
        }
      }
    }
  };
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
      // Carry over the history of a pair that was touching before the rebuild.
      const auto a = g.id[i], b = g.id[jj];
      const auto lo = std::min(a, b), hi = std::max(a, b);
      for (auto q = old.start.empty() ? 0 : old.start[lo]; !old.start.empty() && q < old.start[lo + 1]; ++q)
        if (old.other_id[q] == hi) {
          list.touching[p] = 1;
          list.sliding[p] = old.sliding[q];
          // δ_t changes sign with the order of the pair: re-orient from (lo, hi) to (i, j).
          const double sign = (a == lo) ? 1.0 : -1.0;
          for (int k = 0; k < hs; ++k) list.history[p * hs + k] = sign * old.hist[q * hs + k];
          break;
        }
      ++p;
    });
  }
  x_at_build_ = g.x;
  ++builds_;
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
