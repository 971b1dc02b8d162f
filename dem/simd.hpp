// SIMD lanes for the DEM's pair laws: a Lanes value holds one double per pair of a block of
// kLanes pairs (4 with AVX2, 8 with AVX-512, 1 where the target has no vector unit), and the
// laws are written branch-free with Select, so the same template serves T = double (one pair)
// and T = Lanes (a block). std::experimental::simd (Parallelism TS 2) does the lane work.
#pragma once

#include <experimental/simd>

#include <cstddef>
#include <cstdint>

#include "dem/vec3.hpp"

namespace rocklab::dem {

namespace stdx = std::experimental;
using Lanes = stdx::native_simd<double>;
using LaneMask = Lanes::mask_type;
inline constexpr std::size_t kLanes = Lanes::size();

// cond ? a : b, lane by lane.
[[gnu::always_inline]] inline double Select(bool cond, double a, double b) { return cond ? a : b; }
[[gnu::always_inline]] inline Lanes Select(const LaneMask& cond, const Lanes& a, Lanes b) {
  where(cond, b) = a;
  return b;
}
template <class T, class M>
[[gnu::always_inline]] inline Vec3T<T> Select(const M& cond, const Vec3T<T>& a, const Vec3T<T>& b) {
  return {Select(cond, a.x, b.x), Select(cond, a.y, b.y), Select(cond, a.z, b.z)};
}

[[gnu::always_inline]] inline double Sqrt(double x) { return std::sqrt(x); }
[[gnu::always_inline]] inline Lanes Sqrt(const Lanes& x) { return stdx::sqrt(x); }
[[gnu::always_inline]] inline double Abs(double x) { return std::abs(x); }
[[gnu::always_inline]] inline Lanes Abs(const Lanes& x) { return stdx::abs(x); }
[[gnu::always_inline]] inline double Sum(double x) { return x; }
[[gnu::always_inline]] inline double Sum(const Lanes& x) { return stdx::reduce(x); }
[[gnu::always_inline]] inline bool Any(bool m) { return m; }
[[gnu::always_inline]] inline bool Any(const LaneMask& m) { return stdx::any_of(m); }

// Loads kLanes consecutive values from `at` (single or double precision) as doubles, and
// stores them back.
[[gnu::always_inline]] inline Lanes LoadLanes(const float* at) {
  return stdx::static_simd_cast<Lanes>(stdx::rebind_simd_t<float, Lanes>(at, stdx::element_aligned));
}
[[gnu::always_inline]] inline void StoreLanes(const Lanes& v, float* at) {
  stdx::static_simd_cast<stdx::rebind_simd_t<float, Lanes>>(v).copy_to(at, stdx::element_aligned);
}
[[gnu::always_inline]] inline void StoreLanes(const Lanes& v, double* at) { v.copy_to(at, stdx::element_aligned); }

// The vectors v[index[l]] of the kLanes pairs (a gather from an array of Vec3).
[[gnu::always_inline]] inline Vec3T<Lanes> GatherLanes(const Vec3* v, const std::uint32_t* index) {
  return {Lanes([&](auto l) { return v[index[l]].x; }), Lanes([&](auto l) { return v[index[l]].y; }),
          Lanes([&](auto l) { return v[index[l]].z; })};
}
[[gnu::always_inline]] inline Lanes GatherLanes(const double* v, const std::uint32_t* index) {
  return Lanes([&](auto l) { return v[index[l]]; });
}

}  // namespace rocklab::dem
