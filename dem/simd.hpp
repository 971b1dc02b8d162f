// SIMD lanes for the DEM's pair laws: a Lanes value holds one double per pair of a block of
// kLanes pairs (4 with AVX2, 8 with AVX-512, 1 where the target has no vector unit), and the
// laws are written branch-free with Select, so the same template serves T = double (one pair)
// and T = Lanes (a block). std::experimental::simd (Parallelism TS 2) does the lane work.
#pragma once

// GCC 12's AVX-512 intrinsics start their results from _mm512_undefined_pd(), which its
// -Wmaybe-uninitialized reports once inlined (GCC PR 105593): not a fault of this code. The
// diagnostic state of a header's lines is the one where it is first read, here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#if defined(__AVX512F__)
#include <immintrin.h>
#endif
#include <experimental/simd>
#pragma GCC diagnostic pop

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
  return stdx::static_simd_cast<Lanes>(
      stdx::rebind_simd_t<float, Lanes>(at, stdx::element_aligned));
}
[[gnu::always_inline]] inline void StoreLanes(const Lanes& v, float* at) {
  stdx::static_simd_cast<stdx::rebind_simd_t<float, Lanes>>(v).copy_to(at, stdx::element_aligned);
}
[[gnu::always_inline]] inline void StoreLanes(const Lanes& v, double* at) {
  v.copy_to(at, stdx::element_aligned);
}

// The vectors v[index[l]] of the kLanes pairs (a gather from an array of Vec3): with AVX-512 one
// hardware gather per component (the index times 3 fits an int32 for the engine's particle
// counts, below 2^31 / 3); with AVX2 lane by lane, which measured faster there than its gathers.
#if defined(__AVX512F__)
static_assert(kLanes == 8);
[[gnu::always_inline]] inline __m256i LaneIndex(const std::uint32_t* index) {
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(index));
}
[[gnu::always_inline]] inline Lanes GatherAt(const double* base, __m256i at) {
  return Lanes(_mm512_i32gather_pd(at, base, 8));
}
[[gnu::always_inline]] inline __m256i Times3(__m256i at) {
  return _mm256_mullo_epi32(at, _mm256_set1_epi32(3));
}
#endif

[[gnu::always_inline]] inline Vec3T<Lanes> GatherLanes(const Vec3* v, const std::uint32_t* index) {
  const double* base = &v[0].x;
#if defined(__AVX512F__)
  const auto at = Times3(LaneIndex(index));
  return {GatherAt(base, at), GatherAt(base + 1, at), GatherAt(base + 2, at)};
#else
  return {Lanes([&](auto l) { return base[3 * index[l]]; }),
          Lanes([&](auto l) { return base[3 * index[l] + 1]; }),
          Lanes([&](auto l) { return base[3 * index[l] + 2]; })};
#endif
}
[[gnu::always_inline]] inline Lanes GatherLanes(const double* v, const std::uint32_t* index) {
#if defined(__AVX512F__)
  return GatherAt(v, LaneIndex(index));
#else
  return Lanes([&](auto l) { return v[index[l]]; });
#endif
}

}  // namespace rocklab::dem
