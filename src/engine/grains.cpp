#include "engine/grains.hpp"

#include <cmath>

namespace chute {

void Grains::resize(std::size_t n) {
  x.resize(n); v.resize(n); w.resize(n); f.resize(n); t.resize(n);
  r.resize(n); m.resize(n); inv_m.resize(n); inv_I.resize(n);
  fixed.resize(n); id.resize(n); image_x.resize(n); image_y.resize(n);
}

std::size_t Grains::add(const Vec3& pos, double radius, double rho, bool is_fixed) {
  const std::size_t k = size();
  resize(k + 1);
  x[k] = pos;
  v[k] = w[k] = f[k] = t[k] = Vec3::Zero();
  r[k] = radius;
  m[k] = rho * 4.0 / 3.0 * M_PI * radius * radius * radius;
  inv_m[k] = is_fixed ? 0.0 : 1.0 / m[k];
  inv_I[k] = is_fixed ? 0.0 : 1.0 / (0.4 * m[k] * radius * radius);
  fixed[k] = is_fixed ? 1 : 0;
  id[k] = static_cast<std::int32_t>(k);
  image_x[k] = image_y[k] = 0;
  return k;
}

namespace {
template <class T>
void apply_perm(std::vector<T>& a, const std::vector<std::int32_t>& perm, std::vector<T>& tmp) {
  tmp.resize(a.size());
  for (std::size_t k = 0; k < perm.size(); ++k) tmp[k] = a[perm[k]];
  a.swap(tmp);
}
}  // namespace

void Grains::permute(const std::vector<std::int32_t>& perm) {
  static thread_local std::vector<Vec3> tv;
  static thread_local std::vector<double> td;
  static thread_local std::vector<std::uint8_t> tb;
  static thread_local std::vector<std::int32_t> ti;
  apply_perm(x, perm, tv); apply_perm(v, perm, tv); apply_perm(w, perm, tv);
  apply_perm(f, perm, tv); apply_perm(t, perm, tv);
  apply_perm(r, perm, td); apply_perm(m, perm, td);
  apply_perm(inv_m, perm, td); apply_perm(inv_I, perm, td);
  apply_perm(fixed, perm, tb);
  apply_perm(id, perm, ti); apply_perm(image_x, perm, ti); apply_perm(image_y, perm, ti);
}

std::size_t Grains::count_fixed() const {
  std::size_t n = 0;
  for (auto f8 : fixed) n += f8;
  return n;
}

double density_for_unit_mean_mass(double d_min, double d_max) {
  // <d³> for d uniform on [a, b] is (b⁴ − a⁴) / (4 (b − a)); a == b is the monodisperse limit.
  const double mean_d3 = (d_max > d_min)
                             ? (std::pow(d_max, 4) - std::pow(d_min, 4)) / (4.0 * (d_max - d_min))
                             : d_min * d_min * d_min;
  return 6.0 / (M_PI * mean_d3);
}

}  // namespace chute
