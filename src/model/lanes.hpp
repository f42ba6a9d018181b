#pragma once
// One law, two widths: the parts are written in terms of a scalar type T that is either
// double (one contact: tests, records, the remainder of a pass) or Pack (one contact per SIMD
// lane). Branches are written as choose(condition, if_true, if_false), which is a plain ?:
// for double and a lane-wise blend for packs; both evaluate the same arithmetic.
#include <experimental/simd>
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
CHUTE_INLINE Pack lane_sqrt(const Pack& x) { return stdx::sqrt(x); }
CHUTE_INLINE double lane_abs(double x) { return std::fabs(x); }
CHUTE_INLINE Pack lane_abs(const Pack& x) { return stdx::abs(x); }

}  // namespace chute
