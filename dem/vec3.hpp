// A 3-vector for the DEM's particle arrays and pair laws. Vec3 holds doubles; the pair laws are
// written once for Vec3T<T> with T either double or a pack of SIMD lanes (dem/simd.hpp), so the
// same source serves one pair and a block of them.
#pragma once

#include <cmath>
#include <type_traits>

namespace rocklab::dem {

template <class T>
struct Vec3T {
  T x = 0, y = 0, z = 0;
  [[gnu::always_inline]] Vec3T& operator+=(const Vec3T& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  [[gnu::always_inline]] Vec3T& operator-=(const Vec3T& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  [[gnu::always_inline]] Vec3T& operator*=(const T& s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
};

using Vec3 = Vec3T<double>;

template <class T>
[[gnu::always_inline]] inline Vec3T<T> operator+(Vec3T<T> a, const Vec3T<T>& b) {
  return a += b;
}
template <class T>
[[gnu::always_inline]] inline Vec3T<T> operator-(Vec3T<T> a, const Vec3T<T>& b) {
  return a -= b;
}
template <class T>
[[gnu::always_inline]] inline Vec3T<T> operator-(const Vec3T<T>& a) {
  return {-a.x, -a.y, -a.z};
}
template <class T>
[[gnu::always_inline]] inline Vec3T<T> operator*(const std::type_identity_t<T>& s, Vec3T<T> a) {
  return a *= s;
}
template <class T>
[[gnu::always_inline]] inline Vec3T<T> operator*(Vec3T<T> a, const std::type_identity_t<T>& s) {
  return a *= s;
}
template <class T>
[[gnu::always_inline]] inline T Dot(const Vec3T<T>& a, const Vec3T<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
[[gnu::always_inline]] inline Vec3T<T> Cross(const Vec3T<T>& a, const Vec3T<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
[[gnu::always_inline]] inline double Norm(const Vec3& a) { return std::sqrt(Dot(a, a)); }

// v turned by the small rotation vector theta (|theta| << 1): v + theta x v, the first-order
// rotation DEM codes apply each step (the angles per step are below 1e-4 rad).
template <class T>
[[gnu::always_inline]] inline Vec3T<T> TurnSmall(const Vec3T<T>& v, const Vec3T<T>& theta) {
  return v + Cross(theta, v);
}

}  // namespace rocklab::dem
