#include "dem/packing_dem.hpp"

#include <omp.h>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>

#include "dem/neighbours.hpp"

namespace rocklab::dem {

namespace {

// Below this many spheres a step runs on one thread (the fork costs more than it saves).
constexpr std::size_t kParallelFrom = 2048;
// The statistics' blocks: summed within, then over the blocks in order.
constexpr std::size_t kBlock = 4096;
// Two centres closer than this share of their reach push along nothing (only coincident ones).
constexpr double kTiny = 1e-300;

// -alpha |f| sign(v): the local damping force of one component (none where v = 0).
double Damped(double alpha, double f, double v) {
  return f - alpha * std::abs(f) * ((v > 0 ? 1.0 : 0.0) - (v < 0 ? 1.0 : 0.0));
}

}  // namespace

double SpringStats::RmsOverlap() const {
  return touching > 0 ? std::sqrt(overlap2 / static_cast<double>(touching)) : 0.0;
}

SpringPacking::SpringPacking(const Domain& domain, std::vector<Vec3> position,
                             std::vector<double> target, double scale, double skin, double damping)
    : domain_(domain),
      x_(std::move(position)),
      next_(x_.size()),
      v_(x_.size()),
      target_(std::move(target)),
      scale_(scale),
      skin_(skin),
      damping_(damping) {
  double rmin = 1e300;
  for (const double r : target_) {
    rmax_ = std::max(rmax_, r);
    rmin = std::min(rmin, r);
  }
  if (target_.empty()) return;
  const double sin_t = rmin / (rmax_ + rmin), springs = 2 / (1 - std::sqrt(1 - sin_t * sin_t)) + 3;
  dt_ = std::min(kTimeStep, 2 / std::sqrt(2 * springs));
}

void SpringPacking::Scale(double scale) {
  if (scale > scale_) grown_ += (scale - scale_) * rmax_;
  scale_ = scale;
}

// The full list: for every sphere, in the grid's order, the spheres whose surfaces are within
// the skin of its own.
void SpringPacking::Build() {
  const std::size_t n = x_.size();
  built_ = x_;
  moved_ = grown_ = 0;
  start_.assign(n + 1, 0);
  if (n < 2) {
    neighbours_.clear();
    return;
  }
  const CellGrid grid = MakeCellGrid(x_, 2 * scale_ * rmax_ + skin_);
  // Each thread lists its share of the spheres in a row buffer of its own; the rows are then
  // joined in the spheres' order. The buffers are reserved here, on this thread, for a quarter
  // more than the last build's share: grown by a worker, a buffer would come from that thread's
  // malloc arena, whose pages the engine built later cannot reuse (the 500k disc's peak on two
  // threads: 34 B a sphere more than on one).
  const int threads = n >= kParallelFrom ? omp_get_max_threads() : 1;
  rows_.resize(static_cast<std::size_t>(threads));
  const std::size_t share = (neighbours_.size() + n) / static_cast<std::size_t>(threads);
  for (auto& row : rows_) row.reserve(share + share / 4);
  std::vector<std::size_t> first(static_cast<std::size_t>(threads) + 1, n);
  std::size_t used = 1;
#pragma omp parallel num_threads(threads)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num()),
               nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t a0 = n * t / nt, a1 = n * (t + 1) / nt;
    first[t] = a0;
    if (t == 0) used = nt;
    IndexRun row{rows_[t]};
    for (std::size_t a = a0; a < a1; ++a) {
      NearRow(grid, a, row);
      start_[a + 1] = static_cast<std::uint32_t>(row.used);
    }
    row.list.resize(row.used);
  }
  std::size_t total = 0;
  for (std::size_t t = 0; t < used; ++t) {
    const auto base = static_cast<std::uint32_t>(total);
    for (std::size_t a = first[t]; a < (t + 1 < used ? first[t + 1] : n); ++a)
      start_[a + 1] += base;
    total += rows_[t].size();
  }
  neighbours_.resize(total);
  auto at = neighbours_.begin();
  for (std::size_t t = 0; t < used; ++t) at = std::copy(rows_[t].begin(), rows_[t].end(), at);
}

// Sphere a's neighbours (the spheres whose surfaces are within the skin of its own) appended to
// `row` in the grid's order (AppendNear with AVX-512).
void SpringPacking::NearRow(const CellGrid& grid, std::size_t a, IndexRun& row) const {
#if defined(__AVX512F__)
  const __m512d ta = _mm512_set1_pd(target_[a]), scale = _mm512_set1_pd(scale_),
                skin = _mm512_set1_pd(skin_), zero = _mm512_setzero_pd();
  const auto reach = [&](__m256i b, __mmask8 in) {
    const __m512d tb = _mm512_mask_i32gather_pd(zero, in, b, target_.data(), 8);
    return _mm512_fmadd_pd(scale, _mm512_add_pd(ta, tb), skin);
  };
  AppendNear(grid, x_.data(), static_cast<std::uint32_t>(a), false, reach, row);
#else
  grid.ForCandidates(x_[a], a, [&](std::uint32_t b) {
    const Vec3 d = x_[b] - x_[a];
    const double reach = scale_ * (target_[a] + target_[b]) + skin_;
    if (Dot(d, d) < reach * reach) row.Add(b);
  });
#endif
}

void SpringPacking::Step() {
  if (Stale()) Build();
  const std::size_t n = x_.size();
  const double dt = dt_, alpha = damping_, scale = scale_;
  double moved2 = 0;
#pragma omp parallel for schedule(static) reduction(max : moved2) if (n >= kParallelFrom)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = x_[i];
    const double ri = scale * target_[i];
    double depth2 = 0;
    Vec3 f = domain_.Push(xi, ri, depth2);
    for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k) {
      const std::uint32_t j = neighbours_[k];
      const Vec3 d = xi - x_[j];
      // Branch-free (a neighbour within the skin touches about two times in three, which no
      // predictor follows): the pairs apart add nothing.
      const double dist = std::sqrt(Dot(d, d)), reach = ri + scale * target_[j];
      f += (std::max(0.0, reach - dist) / std::max(dist, kTiny * reach)) * d;
    }
    Vec3 v = v_[i];
    v.x += dt * Damped(alpha, f.x, v.x);
    v.y += dt * Damped(alpha, f.y, v.y);
    v.z += dt * Damped(alpha, f.z, v.z);
    v_[i] = v;
    const Vec3 next = xi + dt * v, moved = next - built_[i];
    next_[i] = next;
    moved2 = std::max(moved2, Dot(moved, moved));
  }
  x_.swap(next_);
  moved_ = std::sqrt(moved2);
}

SpringStats SpringPacking::Stats() {
  if (Stale()) Build();
  const std::size_t n = x_.size(), blocks = (n + kBlock - 1) / kBlock;
  std::vector<SpringStats> part(blocks);
#pragma omp parallel for schedule(static) if (n >= kParallelFrom)
  for (std::size_t b = 0; b < blocks; ++b) {
    SpringStats s;
    for (std::size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
      s.kinetic += 0.5 * Dot(v_[i], v_[i]);
      const double ri = scale_ * target_[i];
      const auto pair = [&](std::size_t j) {
        if (j <= i) return;
        const double overlap = ri + scale_ * target_[j] - Norm(x_[j] - x_[i]);
        if (overlap > 0) {
          s.overlap2 += overlap * overlap;
          ++s.touching;
        }
      };
      for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k) pair(neighbours_[k]);
    }
    part[b] = s;
  }
  SpringStats all;
  for (const SpringStats& s : part) {
    all.kinetic += s.kinetic;
    all.overlap2 += s.overlap2;
    all.touching += s.touching;
  }
  return all;
}

}  // namespace rocklab::dem
