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

void Grains::permute(const std::vector<std::int32_t>& perm, int threads) {
  // Thirteen independent arrays, each reordered whole by one thread with its own scratch.
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    static thread_local std::vector<Vec3> tv;
    static thread_local std::vector<double> td;
    static thread_local std::vector<std::uint8_t> tb;
    static thread_local std::vector<std::int32_t> ti;
#pragma omp for schedule(dynamic, 1)
    for (int a = 0; a < 13; ++a) {
      switch (a) {
        case 0: apply_perm(x, perm, tv); break;
        case 1: apply_perm(v, perm, tv); break;
        case 2: apply_perm(w, perm, tv); break;
        case 3: apply_perm(f, perm, tv); break;
        case 4: apply_perm(t, perm, tv); break;
        case 5: apply_perm(r, perm, td); break;
        case 6: apply_perm(m, perm, td); break;
        case 7: apply_perm(inv_m, perm, td); break;
        case 8: apply_perm(inv_I, perm, td); break;
        case 9: apply_perm(fixed, perm, tb); break;
        case 10: apply_perm(id, perm, ti); break;
        case 11: apply_perm(image_x, perm, ti); break;
        default: apply_perm(image_y, perm, ti); break;
      }
    }
  }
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
