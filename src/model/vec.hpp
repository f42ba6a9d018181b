#pragma once
// Small fixed-size vector math for the whole engine: Eigen's 3-vector, unaligned, no heap.
// The contact law is also evaluated on packs of contacts at once (one per SIMD lane): there
// it uses Vec3T<Pack>, a plain triple of std::experimental::simd values with the same
// operations. Law parts are written once for both (see lanes.hpp).
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <type_traits>

// Law parts are evaluated inside the packed contact loop: they must inline completely.
#define CHUTE_INLINE inline __attribute__((always_inline))

namespace chute {
using Vec3 = Eigen::Vector3d;

// A 3-vector of T (double or a SIMD pack), with the subset of Eigen's interface the law uses.
template <class T>
struct Vec3T {
  T v[3];
  CHUTE_INLINE Vec3T() = default;
  CHUTE_INLINE Vec3T(T a, T b, T c) : v{a, b, c} {}
  CHUTE_INLINE static Vec3T Zero() { return Vec3T(T(0.0), T(0.0), T(0.0)); }
  CHUTE_INLINE T x() const { return v[0]; }
  CHUTE_INLINE T y() const { return v[1]; }
  CHUTE_INLINE T z() const { return v[2]; }
  CHUTE_INLINE T& operator[](int k) { return v[k]; }
  CHUTE_INLINE const T& operator[](int k) const { return v[k]; }
  CHUTE_INLINE T dot(const Vec3T& o) const { return v[0] * o.v[0] + v[1] * o.v[1] + v[2] * o.v[2]; }
  CHUTE_INLINE T squaredNorm() const { return dot(*this); }
  CHUTE_INLINE Vec3T cross(const Vec3T& o) const {
    return Vec3T(v[1] * o.v[2] - v[2] * o.v[1], v[2] * o.v[0] - v[0] * o.v[2], v[0] * o.v[1] - v[1] * o.v[0]);
  }
  CHUTE_INLINE Vec3T operator+(const Vec3T& o) const { return Vec3T(v[0] + o.v[0], v[1] + o.v[1], v[2] + o.v[2]); }
  CHUTE_INLINE Vec3T operator-(const Vec3T& o) const { return Vec3T(v[0] - o.v[0], v[1] - o.v[1], v[2] - o.v[2]); }
  CHUTE_INLINE Vec3T operator-() const { return Vec3T(-v[0], -v[1], -v[2]); }
  CHUTE_INLINE Vec3T operator*(const T& s) const { return Vec3T(v[0] * s, v[1] * s, v[2] * s); }
  CHUTE_INLINE Vec3T operator/(const T& s) const { return Vec3T(v[0] / s, v[1] / s, v[2] / s); }
  CHUTE_INLINE Vec3T& operator+=(const Vec3T& o) { return *this = *this + o; }
  CHUTE_INLINE Vec3T& operator-=(const Vec3T& o) { return *this = *this - o; }
  CHUTE_INLINE Vec3T& operator*=(const T& s) { return *this = *this * s; }
};
template <class T>
CHUTE_INLINE Vec3T<T> operator*(const T& s, const Vec3T<T>& a) { return a * s; }
template <class T, class = std::enable_if_t<!std::is_same_v<T, double>>>
CHUTE_INLINE Vec3T<T> operator*(double s, const Vec3T<T>& a) { return a * T(s); }

}  // namespace chute
