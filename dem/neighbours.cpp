#include "dem/neighbours.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace rocklab::dem {

bool NeighbourList::Stale(const Particles& p) const {
  if (built_at_.size() != p.size()) return true;
  double moved2 = 0;
  for (std::size_t k = 0; k < p.size(); ++k)
    moved2 = std::max(moved2, Moved2(p.position[k], built_at_.data()[k]));
  return StaleAfter(p.size(), moved2);
}

void PositionSnapshot::Take(const std::vector<Vec3>& x) {
  at_.resize(x.size());
  double largest = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    at_[k] = {static_cast<float>(x[k].x), static_cast<float>(x[k].y), static_cast<float>(x[k].z)};
    largest = std::max({largest, std::abs(x[k].x), std::abs(x[k].y), std::abs(x[k].z)});
  }
  // Each coordinate rounds by at most 2^-24 of its magnitude; three of them.
  error_ = std::sqrt(3.0) * std::ldexp(largest, -24);
}

CellGrid MakeCellGrid(const std::vector<Vec3>& x, double reach) {
  CellGrid g;
  g.lo = x[0];
  Vec3 hi = x[0];
  for (const Vec3& q : x) {
    g.lo = {std::min(g.lo.x, q.x), std::min(g.lo.y, q.y), std::min(g.lo.z, q.z)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
  }
  g.cell = reach;
  const auto cells = [&g](double a, double b) {
    return std::max(1L, static_cast<long>(std::floor((b - a) / g.cell)) + 1);
  };
  const double n = static_cast<double>(x.size());
  while (static_cast<double>(cells(g.lo.x, hi.x)) * static_cast<double>(cells(g.lo.y, hi.y)) *
             static_cast<double>(cells(g.lo.z, hi.z)) >
         8.0 * n + 64.0) {
    g.cell *= 2;
  }
  g.nx = cells(g.lo.x, hi.x);
  g.ny = cells(g.lo.y, hi.y);
  g.nz = cells(g.lo.z, hi.z);
  const std::size_t total = g.Index(0, 0, g.nz);
  std::vector<std::uint32_t> of(x.size());
  g.start.assign(total + 1, 0);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const auto c = g.CellOf(x[k]);
    of[k] = static_cast<std::uint32_t>(g.Index(c[0], c[1], c[2]));
    ++g.start[of[k] + 1];
  }
  for (std::size_t c = 0; c < total; ++c) g.start[c + 1] += g.start[c];
  std::vector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
  g.order.resize(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) g.order[fill[of[k]]++] = static_cast<std::uint32_t>(k);
  return g;
}

namespace {

// Sphere a's partners b > a whose surfaces lie within `skin` of its own, into `found` in the
// grid's order (AppendNear with AVX-512).
void NearAbove(const CellGrid& grid, const Particles& p, std::size_t a, double skin,
               IndexRun& found) {
#if defined(__AVX512F__)
  const __m512d ra = _mm512_set1_pd(p.radius[a]), reach_skin = _mm512_set1_pd(skin),
                zero = _mm512_setzero_pd();
  const auto reach = [&](__m256i b, __mmask8 in) {
    const __m512d rb = _mm512_mask_i32gather_pd(zero, in, b, p.radius.data(), 8);
    return _mm512_add_pd(_mm512_add_pd(ra, rb), reach_skin);
  };
  AppendNear(grid, p.position.data(), static_cast<std::uint32_t>(a), true, reach, found);
#else
  grid.ForCandidates(p.position[a], a, [&](std::uint32_t b) {
    if (b <= a) return;
    const Vec3 d = p.position[b] - p.position[a];
    const double reach = p.radius[a] + p.radius[b] + skin;
    if (Dot(d, d) < reach * reach) found.Add(b);
  });
#endif
}

}  // namespace

void NeighbourList::Build(const Particles& p, SortedPairs leave_out) {
  built_at_.Take(p.position);
  pairs_.clear();
  const std::size_t n = p.size();
  if (n < 2) return;
  double rmax = 0;
  for (const double r : p.radius) rmax = std::max(rmax, r);
  // Cells of at least the largest reach. Sphere a's partners b > a, sorted, are merged with the
  // pairs left out, so that the list comes out sorted and never holds those.
  const CellGrid grid = MakeCellGrid(p.position, 2 * rmax + skin_);
  std::vector<std::uint32_t> near;
  std::size_t out = 0;
  for (std::size_t a = 0; a < n; ++a) {
    IndexRun found(near);
    NearAbove(grid, p, a, skin_, found);
    const auto found_end = near.begin() + static_cast<std::ptrdiff_t>(found.used);
    std::sort(near.begin(), found_end);
    const auto ia = static_cast<std::uint32_t>(a);
    while (out < leave_out.count && leave_out.i[out] < ia) ++out;
    for (auto at = near.begin(); at != found_end; ++at) {
      const std::uint32_t b = *at;
      while (out < leave_out.count && leave_out.i[out] == ia && leave_out.j[out] < b) ++out;
      if (out < leave_out.count && leave_out.i[out] == ia && leave_out.j[out] == b) continue;
      pairs_.emplace_back(ia, b);
    }
  }
}

}  // namespace rocklab::dem
