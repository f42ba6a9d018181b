#include "chute/base_builder.hpp"

#include <algorithm>
#include <cmath>

#include "chute/packing.hpp"
#include "engine/engine.hpp"

namespace chute {

namespace {
// Mean over columns (side ≈ 1 d) of the highest value of key(i) among the selected grains.
template <class Sel, class Key>
double column_mean_max(const Grains& g, const Box& box, Sel sel, Key key) {
  const int nx = std::max(1, static_cast<int>(box.lx)), ny = std::max(1, static_cast<int>(box.ly));
  std::vector<double> top(static_cast<std::size_t>(nx) * ny, -1e300);
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!sel(i)) continue;
    double x = g.x[i].x(), y = g.x[i].y();
    Box::wrap(x, box.lx);
    Box::wrap(y, box.ly);
    const int cx = std::min(nx - 1, static_cast<int>(x / box.lx * nx));
    const int cy = std::min(ny - 1, static_cast<int>(y / box.ly * ny));
    auto& t = top[static_cast<std::size_t>(cy) * nx + cx];
    t = std::max(t, key(i));
  }
  double s = 0;
  int c = 0;
  for (double t : top)
    if (t > -1e299) { s += t; ++c; }
  return c ? s / c : 0.0;
}
}  // namespace

BaseResult build_base(const ChuteConfig& cfg, int threads,
                      const std::function<void(double, double)>& progress) {
  std::mt19937_64 rng(cfg.seed * 2654435761ULL + 17);
  const double rho = cfg.density();
  Grains g;
  add_floor(g, cfg.box, rho);
  // A packing of volume fraction ≈ 0.6, in grains of mean volume 1/ρ.
  const std::size_t n = static_cast<std::size_t>(std::llround(0.6 * cfg.box.lx * cfg.box.ly *
                                                              cfg.base.pack_height * rho));
  fill_lattice(g, cfg.box, FillSpec{n, 1.0 + cfg.d_max, cfg.d_min, cfg.d_max, rho, 0.05}, rng);

  ModelParams m;
  m.k_n = cfg.base.k_n;
  m.k_t = cfg.model.k_t / cfg.model.k_n * cfg.base.k_n;
  m.e_n = cfg.base.e_n;
  m.mu = cfg.base.mu;
  m.damping = DampingKind::Restitution;
  m.dt = step_limits(m, cfg.d_min, cfg.d_max).t_contact_mean / 30.0;
  EngineOptions eo;
  eo.threads = threads;
  eo.neighbor = cfg.neighbor;
  Engine e(std::move(g), cfg.box, m, eo);
  const std::size_t n_moving = n;
  const auto chunk = std::max<std::int64_t>(1, static_cast<std::int64_t>(0.5 / m.dt));
  double ke = 1e300;
  // Pour for at least a few free-fall times of the fill height before testing for rest.
  const double t_min = std::sqrt(2.0 * (cfg.base.pack_height / 0.35 + 2.0));
  while (e.time() < cfg.base.max_time) {
    e.advance(chunk);
    ke = kinetic_energy(e.grains()) / n_moving;
    if (progress) progress(e.time(), ke);
    if (e.time() > t_min && ke < cfg.base.settle_ke) break;
  }
  const Grains& p = e.grains();
  auto moving = [&](std::size_t i) { return !p.fixed[i]; };
  const double ztop = column_mean_max(p, cfg.box, moving, [&](std::size_t i) { return p.x[i].z(); });
  BaseResult out;
  out.z_top_layer = ztop;
  out.settle_time = e.time();
  out.final_ke = ke;
  // Keep the top layer and everything within `depth` below it; shift so the base is near z = 0.
  const double zcut = ztop - cfg.base.depth;
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.fixed[i] && p.x[i].z() >= zcut) keep.push_back(i);
  // Stable order by original id, so the base does not depend on the sort state.
  std::sort(keep.begin(), keep.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  for (std::size_t i : keep) {
    Vec3 x = p.x[i];
    x.z() -= zcut;
    Box::wrap(x.x(), cfg.box.lx);
    Box::wrap(x.y(), cfg.box.ly);
    out.base.add(x, p.r[i], rho, true);
  }
  out.z_top_layer -= zcut;
  return out;
}

double base_surface_height(const Grains& g, const Box& box) {
  return column_mean_max(
      g, box, [&](std::size_t i) { return g.fixed[i] != 0; },
      [&](std::size_t i) { return g.x[i].z() + g.r[i]; });
}

void add_flowing_grains(Grains& g, const ChuteConfig& cfg, std::mt19937_64& rng) {
  double zmax = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) zmax = std::max(zmax, g.x[i].z() + g.r[i]);
  fill_lattice(g, cfg.box,
               FillSpec{cfg.flowing_count(), zmax + 0.6 * cfg.d_max, cfg.d_min, cfg.d_max,
                        cfg.density(), 0.1},
               rng);
}

}  // namespace chute
