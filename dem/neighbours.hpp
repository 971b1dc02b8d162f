// Candidate contact pairs by a cell grid with a Verlet skin: every pair whose surfaces are
// closer than `skin` is listed; the list stays valid until some particle has moved more than
// half the skin since it was built (then no pair outside it can have come into contact).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "dem/particles.hpp"
#include "dem/simd.hpp"

namespace rocklab::dem {

// A cell grid over points (cells at least `reach` wide, coarser when the points are spread thin:
// never more than 8 cells a point) with the points sorted by cell (a counting sort: within a
// cell, in index order).
struct CellGrid {
  Vec3 lo;
  double cell = 0;
  long nx = 1, ny = 1, nz = 1;
  std::vector<std::uint32_t> start, order;  // cell c holds order[start[c]] .. order[start[c + 1]]

  std::array<long, 3> CellOf(const Vec3& x) const {
    return {std::min(nx - 1, static_cast<long>((x.x - lo.x) / cell)),
            std::min(ny - 1, static_cast<long>((x.y - lo.y) / cell)),
            std::min(nz - 1, static_cast<long>((x.z - lo.z) / cell))};
  }
  std::size_t Index(long i, long j, long k) const {
    return static_cast<std::size_t>((k * ny + j) * nx + i);
  }
  // visit(s0, s1) for each run order[s0..s1) of the points of the 27 cells about xa: the three
  // cells of a row along x are one run of `order`; the rows in z, y order.
  template <class Visit>
  void ForCandidateRuns(const Vec3& xa, Visit visit) const {
    const auto c = CellOf(xa);
    const long i0 = std::max(0L, c[0] - 1), i1 = std::min(nx - 1, c[0] + 1);
    for (long k = std::max(0L, c[2] - 1); k <= std::min(nz - 1, c[2] + 1); ++k) {
      for (long j = std::max(0L, c[1] - 1); j <= std::min(ny - 1, c[1] + 1); ++j)
        visit(start[Index(i0, j, k)], start[Index(i1, j, k) + 1]);
    }
  }
  // visit(b) for every point b != a of the 27 cells about xa (a's position), cell by cell in
  // z, y, x order.
  template <class Visit>
  void ForCandidates(const Vec3& xa, std::size_t a, Visit visit) const {
    ForCandidateRuns(xa, [&](std::uint32_t s0, std::uint32_t s1) {
      for (std::uint32_t s = s0; s < s1; ++s) {
        if (order[s] != a) visit(order[s]);
      }
    });
  }
};

// An index list filled kChunk at a time from its start: list[0, used) written, Room() where the
// next kChunk go. The list's elements past `used` are room already (none is cleared); it grows a
// page at a time (within a reserve, no page is touched before it is written).
struct IndexRun {
  static constexpr std::uint32_t kChunk = 8;
  explicit IndexRun(std::vector<std::uint32_t>& to) : list(to) {}
  std::uint32_t* Room() {
    if (used + kChunk > list.size()) list.resize(list.size() + 1024);
    return list.data() + used;
  }
  void Add(std::uint32_t b) {
    *Room() = b;
    ++used;
  }
  std::vector<std::uint32_t>& list;
  std::size_t used = 0;
};

#if defined(__AVX512F__)
// The points b of the runs of `grid` about x[a] (ForCandidateRuns) whose centres lie within
// reach(b, in) of a's (b != a; b > a with `above`), appended to `out` in the grid's order, eight
// at a time: their centres by a load a lane where 8 indices can be read (past a run: other
// points'), else by masked gathers; the near ones kept by a compressing store. reach(b, in) gives
// the lanes' reach from their indices b (lanes `in`).
template <class Reach>
void AppendNear(const CellGrid& grid, const Vec3* x, std::uint32_t a, bool above, Reach reach,
                IndexRun& out) {
  constexpr std::uint32_t kChunk = IndexRun::kChunk;
  const __m512d xa = _mm512_set1_pd(x[a].x), ya = _mm512_set1_pd(x[a].y),
                za = _mm512_set1_pd(x[a].z), zero = _mm512_setzero_pd();
  const __m256i self = _mm256_set1_epi32(static_cast<int>(a));
  const double* centres = &x[0].x;
  grid.ForCandidateRuns(x[a], [&](std::uint32_t s0, std::uint32_t s1) {
    for (std::uint32_t s = s0; s < s1; s += kChunk) {
      const auto in = static_cast<__mmask8>(0xFFu >> (kChunk - std::min(kChunk, s1 - s)));
      const __m256i b = _mm256_maskz_loadu_epi32(in, grid.order.data() + s);
      Vec3T<Lanes> xb;
      if (s + kChunk <= grid.order.size()) {
        xb = GatherLanes(x, grid.order.data() + s);
      } else {
        const __m256i b3 = _mm256_add_epi32(b, _mm256_add_epi32(b, b));
        xb = {Lanes(_mm512_mask_i32gather_pd(zero, in, b3, centres, 8)),
              Lanes(_mm512_mask_i32gather_pd(zero, in, b3, centres + 1, 8)),
              Lanes(_mm512_mask_i32gather_pd(zero, in, b3, centres + 2, 8))};
      }
      const __m512d dx = _mm512_sub_pd(static_cast<__m512d>(xb.x), xa);
      const __m512d dy = _mm512_sub_pd(static_cast<__m512d>(xb.y), ya);
      const __m512d dz = _mm512_sub_pd(static_cast<__m512d>(xb.z), za);
      const __m512d d2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy)));
      const __m512d r = reach(b, in);
      const __mmask8 other = above ? _mm256_mask_cmpgt_epu32_mask(in, b, self)
                                   : _mm256_mask_cmpneq_epi32_mask(in, b, self);
      const __mmask8 keep = _mm512_mask_cmp_pd_mask(other, d2, _mm512_mul_pd(r, r), _CMP_LT_OQ);
      _mm256_mask_compressstoreu_epi32(out.Room(), keep, b);
      out.used += static_cast<std::size_t>(__builtin_popcount(keep));
    }
  });
}
#endif

// The spheres' positions at some moment, kept in single precision, to tell how far each has
// moved since: a coordinate's rounding is at most 2^-24 of the largest one's magnitude, so a move
// reads at most error() short of the true one (half the memory of the positions themselves).
class PositionSnapshot {
 public:
  void Take(const std::vector<Vec3>& x);
  void Clear() { at_.clear(); }
  std::size_t size() const { return at_.size(); }
  const Vec3T<float>* data() const { return at_.data(); }
  double error() const { return error_; }
  // Whether a largest squared move moved2 (m^2, read against this snapshot) may exceed `limit`.
  bool Beyond(double moved2, double limit) const {
    const double safe = std::max(0.0, limit - error_);
    return moved2 > safe * safe;
  }
  std::size_t MemoryBytes() const { return at_.capacity() * sizeof(Vec3T<float>); }

 private:
  std::vector<Vec3T<float>> at_;
  double error_ = 0;
};

// The squared distance of x from a snapshot's point.
inline double Moved2(const Vec3& x, const Vec3T<float>& at) {
  const Vec3 d{x.x - double(at.x), x.y - double(at.y), x.z - double(at.z)};
  return Dot(d, d);
}

// The grid of `x` (not empty).
CellGrid MakeCellGrid(const std::vector<Vec3>& x, double reach);

// Pairs (i < j) sorted by (i, j), as two index arrays: the pairs a build leaves out (a bonded
// specimen's bonds, most of its near pairs, which the list then never holds).
struct SortedPairs {
  const std::uint32_t* i = nullptr;
  const std::uint32_t* j = nullptr;
  std::size_t count = 0;
};

class NeighbourList {
 public:
  explicit NeighbourList(double skin) : skin_(skin) {}
  // Whether the list must be rebuilt for the present positions.
  bool Stale(const Particles& p) const;
  // The same for n particles whose largest squared move since the build is moved2 (m^2).
  bool StaleAfter(std::size_t n, double moved2) const {
    return built_at_.size() != n || built_at_.Beyond(moved2, 0.5 * skin_);
  }
  // The positions at the last build (empty while stale for want of one).
  const PositionSnapshot& built_at() const { return built_at_; }
  // Rebuilds; the pairs (i < j) come out sorted, without those of `leave_out`.
  void Build(const Particles& p, SortedPairs leave_out = {});
  const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs() const { return pairs_; }
  double skin() const { return skin_; }
  // Marks the list stale (the radii changed).
  void Invalidate() { built_at_.Clear(); }
  // Gives back the pairs' memory once the caller has taken what it needs of them.
  void ReleasePairs() { std::vector<std::pair<std::uint32_t, std::uint32_t>>().swap(pairs_); }
  std::size_t MemoryBytes() const {
    return built_at_.MemoryBytes() + pairs_.capacity() * sizeof(pairs_[0]);
  }

 private:
  double skin_;
  PositionSnapshot built_at_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_;
};

}  // namespace rocklab::dem
