#include "dem/neighbours.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace rocklab::dem {

bool NeighbourList::Stale(const Particles& p) const {
  if (built_at_.size() != p.size()) return true;
  const double limit = 0.25 * skin_ * skin_;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3 d = p.position[k] - built_at_[k];
    if (Dot(d, d) > limit) return true;
  }
  return false;
}

void NeighbourList::Build(const Particles& p) {
  built_at_ = p.position;
  pairs_.clear();
  const std::size_t n = p.size();
  if (n < 2) return;
  double rmax = 0;
  Vec3 lo = p.position[0], hi = p.position[0];
  for (std::size_t k = 0; k < n; ++k) {
    rmax = std::max(rmax, p.radius[k]);
    lo = {std::min(lo.x, p.position[k].x), std::min(lo.y, p.position[k].y),
          std::min(lo.z, p.position[k].z)};
    hi = {std::max(hi.x, p.position[k].x), std::max(hi.y, p.position[k].y),
          std::max(hi.z, p.position[k].z)};
  }
  // Cells of at least the largest reach; coarser when the particles are spread thin (a sparse
  // box must not cost more cells than a few per particle).
  double cell = 2 * rmax + skin_;
  const auto cells = [&](double a, double b) {
    return std::max(1L, static_cast<long>(std::floor((b - a) / cell)) + 1);
  };
  while (static_cast<double>(cells(lo.x, hi.x)) * static_cast<double>(cells(lo.y, hi.y)) *
             static_cast<double>(cells(lo.z, hi.z)) >
         8.0 * static_cast<double>(n) + 64.0) {
    cell *= 2;
  }
  const long nx = cells(lo.x, hi.x), ny = cells(lo.y, hi.y), nz = cells(lo.z, hi.z);
  const auto cell_of = [&](const Vec3& x) {
    const long i = std::min(nx - 1, static_cast<long>((x.x - lo.x) / cell));
    const long j = std::min(ny - 1, static_cast<long>((x.y - lo.y) / cell));
    const long k = std::min(nz - 1, static_cast<long>((x.z - lo.z) / cell));
    return std::array<long, 3>{i, j, k};
  };
  // Particles sorted by cell (counting sort): start[c] .. start[c + 1].
  const std::size_t total = static_cast<std::size_t>(nx * ny * nz);
  std::vector<std::uint32_t> start(total + 1, 0), order(n);
  std::vector<std::uint32_t> of(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto c = cell_of(p.position[k]);
    of[k] = static_cast<std::uint32_t>((c[2] * ny + c[1]) * nx + c[0]);
    ++start[of[k] + 1];
  }
  for (std::size_t c = 0; c < total; ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < n; ++k) order[fill[of[k]]++] = static_cast<std::uint32_t>(k);
  for (std::size_t a = 0; a < n; ++a) {
    const auto c = cell_of(p.position[a]);
    for (long dz = -1; dz <= 1; ++dz) {
      for (long dy = -1; dy <= 1; ++dy) {
        for (long dx = -1; dx <= 1; ++dx) {
          const long i = c[0] + dx, j = c[1] + dy, k = c[2] + dz;
          if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) continue;
          const std::size_t cc = static_cast<std::size_t>((k * ny + j) * nx + i);
          for (std::uint32_t s = start[cc]; s < start[cc + 1]; ++s) {
            const std::uint32_t b = order[s];
            if (b <= a) continue;
            const Vec3 d = p.position[b] - p.position[a];
            const double reach = p.radius[a] + p.radius[b] + skin_;
            if (Dot(d, d) < reach * reach) pairs_.push_back({static_cast<std::uint32_t>(a), b});
          }
        }
      }
    }
  }
  std::sort(pairs_.begin(), pairs_.end());
}

}  // namespace rocklab::dem
