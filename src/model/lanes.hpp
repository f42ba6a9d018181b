#pragma once
// One law, two widths: the parts are written in terms of a scalar type T that is either
// double (one contact: tests, records, the remainder of a pass) or Pack (one contact per SIMD
// lane). Branches are written as choose(condition, if_true, if_false), which is a plain ?:
// for double and a lane-wise blend for packs; both evaluate the same arithmetic.
#include <experimental/simd>
#if defined(__AVX__) || defined(__AVX512F__)
#include <immintrin.h>
#endif
#include <cstdint>
#include <cmath>
#include <type_traits>
#include <utility>

#include "model/vec.hpp"

namespace chute {

namespace stdx = std::experimental;
using Pack = stdx::native_simd<double>;
using PackMask = Pack::mask_type;

// Scalar type of a 3-vector (Eigen Vec3 -> double, Vec3T<T> -> T) and its comparison result.
template <class V>
using scalar_of = std::decay_t<decltype(std::declval<const V&>().x())>;
template <class T>
using mask_of = decltype(std::declval<T>() > std::declval<T>());

CHUTE_INLINE double choose(bool c, double a, double b) { return c ? a : b; }
CHUTE_INLINE Pack choose(const PackMask& c, const Pack& a, Pack b) {
  stdx::where(c, b) = a;
  return b;
}
template <class M, class V>
CHUTE_INLINE V choose3(const M& c, const V& a, const V& b) {
  V out = b;
  for (int k = 0; k < 3; ++k) out[k] = choose(c, a[k], b[k]);
  return out;
}

CHUTE_INLINE double lane_sqrt(double x) { return std::sqrt(x); }
template <class P = Pack>
CHUTE_INLINE P lane_sqrt(const P& x) {  // (the intrinsic where known: GCC 12's simd sqrt warns)
#if defined(__AVX512F__)
  if constexpr (P::size() == 8) return P(_mm512_maskz_sqrt_pd(0xFF, static_cast<__m512d>(x)));
#endif
#if defined(__AVX__)
  if constexpr (P::size() == 4) return P(_mm256_sqrt_pd(static_cast<__m256d>(x)));
#endif
  return stdx::sqrt(x);
}
CHUTE_INLINE double lane_abs(double x) { return std::fabs(x); }
CHUTE_INLINE Pack lane_abs(const Pack& x) { return stdx::abs(x); }

// The pack base[idx[0]], ..., base[idx[W-1]] (idx: offsets in doubles): one hardware gather
// where the target has it, lane by lane otherwise.
template <class P = Pack>
CHUTE_INLINE P gather(const double* base, const std::int32_t* idx) {
#if defined(__AVX512F__)
  if constexpr (P::size() == 8)
    return P(_mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xFF,
                                      _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx)), base, 8));
#endif
#if defined(__AVX2__)
  if constexpr (P::size() == 4)
    return P(_mm256_mask_i32gather_pd(_mm256_setzero_pd(), base, _mm_loadu_si128(reinterpret_cast<const __m128i*>(idx)),
                                      _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), 8));
#endif
  return P([&](auto l) { return base[idx[l]]; });
}

// Components 0, 1, 2 of the 3-vectors base[3 idx[l] ...] (an array of Vec3's doubles, or a
// pair history of three doubles) as three packs: one 256-bit load per lane (masked to the
// three doubles, so it never reads past the array) and a transposition in registers (the
// masked forms of the shuffles: GCC 12 warns about the undefined source of the plain ones). On the
// Zen 5 of docs/performance.md three hardware gathers of eight cost ~3x as much; the values
// are the same, so results do not change by a bit.
#if defined(__AVX512F__) && defined(__AVX512VL__)
CHUTE_INLINE void gather_xyz8(const double* base, const std::int32_t* idx, __m512d& x, __m512d& y, __m512d& z) {
  auto ld = [&](int l) __attribute__((always_inline)) {
    return _mm256_maskz_loadu_pd(0x7, base + 3 * static_cast<std::ptrdiff_t>(idx[l]));
  };
  auto two = [&](int a, int b) __attribute__((always_inline)) {  // [x y z _ | x y z _] of lanes a, b
    return _mm512_mask_broadcast_f64x4(_mm512_maskz_broadcast_f64x4(0x0F, ld(a)), 0xF0, ld(b));
  };
  const __m512d v0 = two(0, 4), v1 = two(1, 5), v2 = two(2, 6), v3 = two(3, 7);
  const __m512d t0 = _mm512_maskz_unpacklo_pd(0xFF, v0, v1);  // x0 x1 z0 z1 x4 x5 z4 z5
  const __m512d t1 = _mm512_maskz_unpackhi_pd(0xFF, v0, v1);  // y0 y1 .  .  y4 y5 .  .
  const __m512d t2 = _mm512_maskz_unpacklo_pd(0xFF, v2, v3);  // x2 x3 z2 z3 x6 x7 z6 z7
  const __m512d t3 = _mm512_maskz_unpackhi_pd(0xFF, v2, v3);  // y2 y3 .  .  y6 y7 .  .
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  x = _mm512_maskz_permutex2var_pd(0xFF, t0, lo, t2);
  y = _mm512_maskz_permutex2var_pd(0xFF, t1, lo, t3);
  z = _mm512_maskz_permutex2var_pd(0xFF, t0, hi, t2);
}
#endif
#if defined(__AVX2__)
CHUTE_INLINE void gather_xyz4(const double* base, const std::int32_t* idx, __m256d& x, __m256d& y, __m256d& z) {
  const __m256i m = _mm256_setr_epi64x(-1, -1, -1, 0);
  auto ld = [&](int l) __attribute__((always_inline)) {
    return _mm256_maskload_pd(base + 3 * static_cast<std::ptrdiff_t>(idx[l]), m);
  };
  const __m256d a0 = ld(0), a1 = ld(1), a2 = ld(2), a3 = ld(3);
  const __m256d t0 = _mm256_unpacklo_pd(a0, a1), t1 = _mm256_unpackhi_pd(a0, a1);  // x0 x1 z0 z1 | y0 y1 . .
  const __m256d t2 = _mm256_unpacklo_pd(a2, a3), t3 = _mm256_unpackhi_pd(a2, a3);
  x = _mm256_permute2f128_pd(t0, t2, 0x20);
  y = _mm256_permute2f128_pd(t1, t3, 0x20);
  z = _mm256_permute2f128_pd(t0, t2, 0x31);
}
#endif
template <class P = Pack>
CHUTE_INLINE Vec3T<P> gather_xyz(const double* base, const std::int32_t* idx) {
#if defined(__AVX512F__) && defined(__AVX512VL__)
  if constexpr (P::size() == 8) {
    __m512d x, y, z;
    gather_xyz8(base, idx, x, y, z);
    return Vec3T<P>(P(x), P(y), P(z));
  }
#endif
#if defined(__AVX2__)
  if constexpr (P::size() == 4) {
    __m256d x, y, z;
    gather_xyz4(base, idx, x, y, z);
    return Vec3T<P>(P(x), P(y), P(z));
  }
#endif
  return Vec3T<P>(P([&](auto l) { return base[3 * idx[l]]; }), P([&](auto l) { return base[3 * idx[l] + 1]; }),
                  P([&](auto l) { return base[3 * idx[l] + 2]; }));
}

}  // namespace chute
