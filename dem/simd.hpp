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

// The vectors v[index[l]] of the kLanes pairs (a gather from an array of Vec3). With AVX-512:
// each vector's three components by one masked load (the fourth double is neither read nor can
// it fault), two vectors to a register, then a transpose: the 6,602-sphere disc's whole step
// 12-17 % faster than with a hardware gather a component, lane-by-lane loads 7 %. A single
// array's values by one hardware gather (the index fits an int32). With AVX2 lane by lane, which
// measured faster there than its gathers.
#if defined(__AVX512F__)
static_assert(kLanes == 8);
[[gnu::always_inline]] inline __m256i LaneIndex(const std::uint32_t* index) {
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(index));
}
[[gnu::always_inline]] inline Lanes GatherAt(const double* base, __m256i at) {
  return Lanes(_mm512_i32gather_pd(at, base, 8));
}
// Lanes l and l + 4: (x, y, z, 0) of v[index[l]] in the low half, of v[index[l + 4]] in the high.
[[gnu::always_inline]] inline __m512d TwoVectors(const Vec3* v, const std::uint32_t* index, int l) {
  const __m256d low = _mm256_maskz_loadu_pd(0x7, &v[index[l]].x);
  const __m256d high = _mm256_maskz_loadu_pd(0x7, &v[index[l + 4]].x);
  return _mm512_insertf64x4(_mm512_castpd256_pd512(low), high, 1);
}
#endif

#if defined(__AVX512F__)
// Lanes whose indices all lie within the 5 particles from the first lane's, as the i of a block
// of bonds in pair order mostly do (each particle is the i of about four): an array's values are
// read by one or two loads of 8 doubles from the first and one permute a component, instead of a
// load a lane and a transpose. `near` when the block is such and the arrays (of n particles)
// hold 8 from its first (the loads' reach).
struct NearLanes {
  std::uint32_t first;
  __m512i at, at3;  // index - first, and 3 times it (64-bit lanes)
  bool near;
  NearLanes(const std::uint32_t* index, std::size_t n) : first(index[0]) {
    const __m256i rel = _mm256_sub_epi32(LaneIndex(index), _mm256_set1_epi32(int(first)));
    near = _mm256_cmple_epu32_mask(rel, _mm256_set1_epi32(4)) == 0xFF && first + 8 <= n;
    at = _mm512_cvtepu32_epi64(rel);
    at3 = _mm512_add_epi64(at, _mm512_add_epi64(at, at));
  }
  [[gnu::always_inline]] Vec3T<Lanes> Gather(const Vec3* v) const {
    const double* base = &v[first].x;
    const __m512d a = _mm512_loadu_pd(base), b = _mm512_loadu_pd(base + 8);
    const __m512i one = _mm512_set1_epi64(1), y = _mm512_add_epi64(at3, one),
                  z = _mm512_add_epi64(y, one);
    return {Lanes(_mm512_permutex2var_pd(a, at3, b)), Lanes(_mm512_permutex2var_pd(a, y, b)),
            Lanes(_mm512_permutex2var_pd(a, z, b))};
  }
  [[gnu::always_inline]] Lanes Gather(const double* v) const {
    return Lanes(_mm512_permutexvar_pd(at, _mm512_loadu_pd(v + first)));
  }
};
#endif

[[gnu::always_inline]] inline Vec3T<Lanes> GatherLanes(const Vec3* v, const std::uint32_t* index) {
#if defined(__AVX512F__)
  const __m512d r0 = TwoVectors(v, index, 0), r1 = TwoVectors(v, index, 1),
                r2 = TwoVectors(v, index, 2), r3 = TwoVectors(v, index, 3);
  // Per half: (x_a x_b z_a z_b) and (y_a y_b 0 0) of lanes a, b = (0, 1) and (2, 3).
  const __m512d xz01 = _mm512_unpacklo_pd(r0, r1), y01 = _mm512_unpackhi_pd(r0, r1);
  const __m512d xz23 = _mm512_unpacklo_pd(r2, r3), y23 = _mm512_unpackhi_pd(r2, r3);
  const __m512i low = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i high = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  return {Lanes(_mm512_permutex2var_pd(xz01, low, xz23)),
          Lanes(_mm512_permutex2var_pd(y01, low, y23)),
          Lanes(_mm512_permutex2var_pd(xz01, high, xz23))};
#else
  const double* base = &v[0].x;
  return {Lanes([&](auto l) { return base[3 * index[l]]; }),
          Lanes([&](auto l) { return base[3 * index[l] + 1]; }),
          Lanes([&](auto l) { return base[3 * index[l] + 2]; })};
#endif
}
// Stores 8 values of each of kLanes pairs as 8 single-precision records, one a pair: record l at
// at + 8 l holds rows[0..7] of lane l (a transpose of the rows).
[[gnu::always_inline]] inline void StoreRecords(const Lanes (&rows)[8], float* at) {
#if defined(__AVX512F__)
  __m256 r[8];
  for (int c = 0; c < 8; ++c) r[c] = _mm512_cvtpd_ps(static_cast<__m512d>(rows[c]));
  // Pairs of rows interleaved, then quadruples, then the halves of lanes 0-3 and 4-7 joined.
  __m256 t[8], u[8];
  for (int c = 0; c < 8; c += 2) {
    t[c] = _mm256_unpacklo_ps(r[c], r[c + 1]);
    t[c + 1] = _mm256_unpackhi_ps(r[c], r[c + 1]);
  }
  for (int c = 0; c < 8; c += 4) {
    u[c] = _mm256_shuffle_ps(t[c], t[c + 2], 0x44);
    u[c + 1] = _mm256_shuffle_ps(t[c], t[c + 2], 0xEE);
    u[c + 2] = _mm256_shuffle_ps(t[c + 1], t[c + 3], 0x44);
    u[c + 3] = _mm256_shuffle_ps(t[c + 1], t[c + 3], 0xEE);
  }
  for (int l = 0; l < 4; ++l) {
    _mm256_storeu_ps(at + 8 * l, _mm256_permute2f128_ps(u[l], u[l + 4], 0x20));
    _mm256_storeu_ps(at + 8 * (l + 4), _mm256_permute2f128_ps(u[l], u[l + 4], 0x31));
  }
#else
  for (std::size_t l = 0; l < kLanes; ++l) {
    for (std::size_t c = 0; c < 8; ++c) at[8 * l + c] = static_cast<float>(rows[c][l]);
  }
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
