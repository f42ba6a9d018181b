#pragma once
// Pass A of the force kernel: which listed pairs touch at this step. Runs over a flat range of
// pairs (their grain i in `row`), writes the touching ones to a compact index (pair, i) and, when
// Update, forgets the spring of a pair that has just separated. Eight pairs per instruction with
// AVX-512 (gathers, a mask compare, a compress), one pair at a time otherwise; both decide with
// the same arithmetic as the law's geometry in pass B.
#include <cstdint>
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512BW__)
#include <immintrin.h>
#define CHUTE_TOUCH_AVX512 1
#endif

#include "model/lanes.hpp"
#include "model/vec.hpp"

namespace chute {

struct TouchInput {
  const Vec3* x;
  const double* r;
  const std::int32_t* row;  // grain i of each pair
  const std::int32_t* j;
  const std::int8_t *sx, *sy;
  double lx, ly;
};

struct TouchHistory {  // written when a pair has just separated (Update only)
  std::uint8_t *touching, *sliding;
  double* history;
  int hs;
  CHUTE_INLINE void forget(std::int32_t p) const {
    touching[p] = 0;
    sliding[p] = 0;
    for (int k = 0; k < hs; ++k) history[static_cast<std::size_t>(p) * hs + k] = 0.0;
  }
};

// Pairs [p0, p1) -> pair[0..n), gi[0..n); returns n. `pair` and `gi` hold p1 - p0 + 8 entries
// (the packed path stores whole vectors past the last touching pair).
template <bool Update>
std::size_t touching_pairs(const TouchInput& in, const TouchHistory& h, std::int32_t p0, std::int32_t p1,
                           std::int32_t* pair, std::int32_t* gi) {
  std::size_t nk = 0;
  std::int32_t p = p0;
#if defined(CHUTE_TOUCH_AVX512)
  {
    const double* X = in.x->data();
    // (The masked forms: GCC 12 warns about the undefined source of the unmasked ones.)
    const __m512d z = _mm512_setzero_pd();
    auto gather = [&](__m256i idx, const double* base) __attribute__((always_inline)) {
      return _mm512_mask_i32gather_pd(z, 0xFF, idx, base, 8);
    };
    auto to_pd = [&](const std::int8_t* s) __attribute__((always_inline)) {
      return _mm512_maskz_cvtepi32_pd(0xFF, _mm256_cvtepi8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(s))));
    };
    const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m512d lx = _mm512_set1_pd(in.lx), ly = _mm512_set1_pd(in.ly);
    for (; p + 8 <= p1; p += 8) {
      const __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in.row + p));
      const __m256i vj = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in.j + p));
      __m512d xi, yi, zi, xj, yj, zj;  // positions by loads and a transposition (model/lanes.hpp)
      gather_xyz8(X, in.row + p, xi, yi, zi);
      gather_xyz8(X, in.j + p, xj, yj, zj);
      const __m512d sx = to_pd(in.sx + p);
      const __m512d sy = to_pd(in.sy + p);
      const __m512d dx = _mm512_sub_pd(_mm512_sub_pd(xi, xj), _mm512_mul_pd(sx, lx));
      const __m512d dy = _mm512_sub_pd(_mm512_sub_pd(yi, yj), _mm512_mul_pd(sy, ly));
      const __m512d dz = _mm512_sub_pd(zi, zj);
      const __m512d rs = _mm512_add_pd(gather(vi, in.r), gather(vj, in.r));
      const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
      const __mmask8 t = _mm512_cmp_pd_mask(d2, _mm512_mul_pd(rs, rs), _CMP_LT_OQ);
      if constexpr (Update) {
        const __mmask16 was = _mm_test_epi8_mask(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(h.touching + p)),
                                                 _mm_set1_epi8(-1));
        unsigned gone = static_cast<unsigned>(was) & 0xFFu & ~static_cast<unsigned>(t);
        while (gone) {  // rare: a contact has just ended
          h.forget(p + __builtin_ctz(gone));
          gone &= gone - 1;
        }
      }
      const __m256i pv = _mm256_add_epi32(_mm256_set1_epi32(p), iota);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(pair + nk), _mm256_maskz_compress_epi32(t, pv));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(gi + nk), _mm256_maskz_compress_epi32(t, vi));
      nk += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(t)));
    }
  }
#endif
  for (; p < p1; ++p) {
    const std::int32_t i = in.row[p], j = in.j[p];
    const Vec3& a = in.x[i];
    const Vec3& b = in.x[j];
    const double dx = (a.x() - b.x()) - in.sx[p] * in.lx, dy = (a.y() - b.y()) - in.sy[p] * in.ly, dz = a.z() - b.z();
    const double rs = in.r[i] + in.r[j];
    const bool t = dx * dx + dy * dy + dz * dz < rs * rs;
    if constexpr (Update) {
      // One branch on the combined condition, which is rarely true (branching on the old
      // touching flag alone would be mispredicted).
      if (static_cast<bool>(h.touching[p] & !t)) h.forget(p);
    }
    pair[nk] = p;
    gi[nk] = i;
    nk += t;
  }
  return nk;
}

}  // namespace chute
