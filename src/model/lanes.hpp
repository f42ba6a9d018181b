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

}  // namespace chute
