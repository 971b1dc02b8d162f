#include "dic/propagation.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <queue>

#include "dic/median_test.hpp"

namespace rocklab::dic {

namespace {

// Matched points whose neighbours are propagated to together (in parallel).
constexpr int kBatch = 128;

// The matches of one frame that cannot be trusted: 1 - ZNCC above 10 x the frame's median and
// above 0.01 (a right match scores what the frame's noise and texture allow; a wrong local
// optimum, 0.80-0.87 against 0.999, does not), or a displacement that fails the normalised
// median test of Westerweel and Scarano (2005) against what its matched 3 x 3 neighbours' warps
// predict at its subset centre (so a steep but smooth gradient predicts itself): the departure
// from the predictions' median over their own median departure + 0.1 px, above 2.
std::vector<std::uint8_t> Suspicious(int cols, int rows, const std::vector<std::uint8_t>& done,
                                     const std::vector<IcgnResult>& results,
                                     const std::vector<int>& cx, const std::vector<int>& cy) {
  const std::size_t n = done.size();
  std::vector<double> miss;
  for (std::size_t k = 0; k < n; ++k) {
    if (done[k]) miss.push_back(1.0 - results[k].zncc);
  }
  std::vector<std::uint8_t> out(n, 0);
  if (miss.empty()) return out;
  const double limit = std::max(0.01, 10.0 * MedianInPlace(miss));
  std::vector<double> pu, pv;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(cols) +
                            static_cast<std::size_t>(i);
      if (!done[k]) continue;
      if (1.0 - results[k].zncc > limit) {
        out[k] = 1;
        continue;
      }
      pu.clear();
      pv.clear();
      ForEachNeighbour(cols, rows, i, j, [&](std::size_t q, int, int) {
        if (!done[q]) return;
        const Warp w = Recentred(results[q].warp, cx[k] - cx[q], cy[k] - cy[q]);
        pu.push_back(w.u);
        pv.push_back(w.v);
      });
      if (pu.size() < 3) continue;
      out[k] = NormalisedMedianResidual(pu, results[k].warp.u) > 2.0 ||
               NormalisedMedianResidual(pv, results[k].warp.v) > 2.0;
    }
  }
  return out;
}

// Integer ZNCC search of the reference subset around (x, y) in `target`, then IC-GN.
// The shift of the target against the reference over a block around (x, y), by phase
// correlation (FFT, Hann-windowed): a guess that does not depend on any earlier warp, for a
// step beyond the integer search. The block is the largest power of two up to 256 px that fits.
std::optional<std::array<double, 2>> BlockShift(const Image& ref, const Image& target, int x,
                                                int y) {
  int side = 256;
  while (side > 32 && (side > ref.width || side > ref.height)) side /= 2;
  if (side > ref.width || side > ref.height) return std::nullopt;
  const int x0 = std::clamp(x - side / 2, 0, ref.width - side),
            y0 = std::clamp(y - side / 2, 0, ref.height - side);
  const cv::Mat a(ref.height, ref.width, CV_32F, const_cast<float*>(ref.pixels.data()));
  const cv::Mat b(target.height, target.width, CV_32F, const_cast<float*>(target.pixels.data()));
  cv::Mat window;
  cv::createHanningWindow(window, cv::Size(side, side), CV_32F);
  double response = 0.0;
  const cv::Point2d shift = cv::phaseCorrelate(a(cv::Rect(x0, y0, side, side)),
                                               b(cv::Rect(x0, y0, side, side)), window, &response);
  if (!(response > 0.05)) return std::nullopt;
  return std::array<double, 2>{shift.x, shift.y};
}

IcgnResult SeedAt(const Image& ref, const Image& target, const Interpolator& target_spline, int x,
                  int y, int search, ReferenceSubset& subset, int r, double shift_x = 0.0,
                  double shift_y = 0.0);

// The seed's match: an integer ZNCC search of +-search px, and where that fails or correlates
// poorly, the same search of +-8 px about the block's phase-correlation shift.
IcgnResult SeedSearch(const Image& ref, const Image& target, const Interpolator& target_spline,
                      int x, int y, int search, ReferenceSubset& subset, int r) {
  IcgnResult near = SeedAt(ref, target, target_spline, x, y, search, subset, r);
  if (near.status == PointStatus::kOk && near.zncc > 0.9) return near;
  const std::optional<std::array<double, 2>> shift = BlockShift(ref, target, x, y);
  if (!shift) return near;
  const IcgnResult far =
      SeedAt(ref, target, target_spline, x, y, 8, subset, r, (*shift)[0], (*shift)[1]);
  return far.status == PointStatus::kOk && (near.status != PointStatus::kOk || far.zncc > near.zncc)
             ? far
             : near;
}

IcgnResult SeedAt(const Image& ref, const Image& target, const Interpolator& target_spline, int x,
                  int y, int search, ReferenceSubset& subset, int r, double shift_x,
                  double shift_y) {
  subset.Reset(x, y);
  if (subset.status() != PointStatus::kOk) return IcgnResult{{}, 0, 0, subset.status()};
  const int tx = x + static_cast<int>(std::lround(shift_x)),
            ty = y + static_cast<int>(std::lround(shift_y));
  const int sx0 = std::max(0, tx - r - search), sy0 = std::max(0, ty - r - search);
  const int sx1 = std::min(target.width, tx + r + search + 1),
            sy1 = std::min(target.height, ty + r + search + 1);
  if (sx1 <= sx0 || sy1 <= sy0) return IcgnResult{{}, 0, 0, PointStatus::kOutsideImage};
  cv::Mat templ(2 * r + 1, 2 * r + 1, CV_32F);
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) templ.at<float>(dy + r, dx + r) = ref.at(x + dx, y + dy);
  }
  cv::Mat area(sy1 - sy0, sx1 - sx0, CV_32F);
  for (int yy = sy0; yy < sy1; ++yy) {
    for (int xx = sx0; xx < sx1; ++xx) area.at<float>(yy - sy0, xx - sx0) = target.at(xx, yy);
  }
  if (area.cols < templ.cols || area.rows < templ.rows)
    return IcgnResult{{}, 0, 0, PointStatus::kOutsideImage};
  cv::Mat score;
  cv::matchTemplate(area, templ, score, cv::TM_CCOEFF_NORMED);
  cv::Point best;
  cv::minMaxLoc(score, nullptr, nullptr, nullptr, &best);
  Warp guess;
  guess.u = sx0 + best.x + r - x;
  guess.v = sy0 + best.y + r - y;
  return subset.Match(target_spline, guess);
}

// Every point with a previous warp starts from it; a previous warp that led a point astray (a
// large step) is no start: such points are matched again from their neighbours.
void FromPreviousWarps(const FrameInputs& in, const std::vector<Warp>& warps,
                       const std::vector<std::uint8_t>& have, FrameMatch& m) {
  const std::size_t n = m.done.size();
#pragma omp parallel num_threads(in.threads)
  {
    ReferenceSubset subset(in.ref, in.icgn);
#pragma omp for schedule(dynamic, 16)
    for (std::size_t k = 0; k < n; ++k) {
      if (!have[k] || !in.trackable[k]) continue;
      subset.Reset(m.cx[k], m.cy[k]);
      m.results[k] = subset.Match(in.spline, warps[k]);
      m.done[k] = m.results[k].status == PointStatus::kOk;
    }
  }
  const std::vector<std::uint8_t> astray =
      Suspicious(in.grid.cols, in.grid.rows, m.done, m.results, m.cx, m.cy);
  for (std::size_t k = 0; k < n; ++k) m.done[k] = m.done[k] && !astray[k];
}

using Queue = std::priority_queue<std::pair<double, std::size_t>>;

// f(q) for each 4-neighbour q of grid point k, in the order +x, -x, +y, -y.
template <class F>
void ForEachEdgeNeighbour(int cols, int rows, std::size_t k, F&& f) {
  const int i = static_cast<int>(k % static_cast<std::size_t>(cols));
  const int j = static_cast<int>(k / static_cast<std::size_t>(cols));
  const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
  for (int d = 0; d < 4; ++d) {
    const int ni = i + di[d], nj = j + dj[d];
    if (ni < 0 || nj < 0 || ni >= cols || nj >= rows) continue;
    f(static_cast<std::size_t>(nj) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(ni));
  }
}

// The untried neighbours of up to kBatch best-correlated queued points, each matched in parallel
// from its parent's warp re-expanded about it; the matched ones join the queue.
void PropagateBatch(const FrameInputs& in, Queue& queue, FrameMatch& m,
                    std::vector<std::pair<std::size_t, std::size_t>>& batch) {
  const int cols = in.grid.cols, rows = in.grid.rows;
  batch.clear();
  for (int popped = 0; popped < kBatch && !queue.empty(); ++popped) {
    const std::size_t k = queue.top().second;
    queue.pop();
    ForEachEdgeNeighbour(cols, rows, k, [&](std::size_t q) {
      if (m.done[q] || m.tried[q] || !in.trackable[q]) return;
      m.tried[q] = 1;
      batch.push_back({q, k});
    });
  }
#pragma omp parallel num_threads(in.threads)
  {
    ReferenceSubset local(in.ref, in.icgn);
#pragma omp for schedule(dynamic, 4)
    for (std::size_t b = 0; b < batch.size(); ++b) {
      const auto [q, k] = batch[b];
      local.Reset(m.cx[q], m.cy[q]);
      m.results[q] = local.Match(
          in.spline, Recentred(m.results[k].warp, m.cx[q] - m.cx[k], m.cy[q] - m.cy[k]));
    }
  }
  for (const auto& [q, k] : batch) {
    if (m.results[q].status != PointStatus::kOk) continue;
    m.done[q] = 1;
    queue.push({m.results[q].zncc, q});
  }
}

// The untried trackable point nearest the grid centre, or n when none is left.
std::size_t NextSeed(const FrameInputs& in, const FrameMatch& m) {
  const TrackResult& g = in.grid;
  const double gx = g.origin_x + 0.5 * (g.cols - 1) * g.step,
               gy = g.origin_y + 0.5 * (g.rows - 1) * g.step;
  const std::size_t n = m.done.size();
  std::size_t seed = n;
  double best = 1e300;
  for (std::size_t k = 0; k < n; ++k) {
    if (m.done[k] || m.tried[k] || !in.trackable[k]) continue;
    const double d = (g.x[k] - gx) * (g.x[k] - gx) + (g.y[k] - gy) * (g.y[k] - gy);
    if (d < best) {
      best = d;
      seed = k;
    }
  }
  return seed;
}

// Reliability-guided propagation into every point not matched yet, from seeds if needed: the
// best-correlated matched points (a batch of them, highest ZNCC first) hand their warps,
// re-expanded about each neighbour, to their untried neighbours, which are matched in parallel
// and join the queue.
void Propagate(const FrameInputs& in, FrameMatch& m) {
  const std::size_t n = m.done.size();
  ReferenceSubset subset(in.ref, in.icgn);
  Queue queue;
  for (std::size_t k = 0; k < n; ++k) {
    if (m.done[k]) queue.push({m.results[k].zncc, k});
  }
  std::vector<std::pair<std::size_t, std::size_t>> batch;  // (point, parent)
  for (int seeds = 0; seeds < 64; ++seeds) {
    while (!queue.empty()) PropagateBatch(in, queue, m, batch);
    const std::size_t seed = NextSeed(in, m);
    if (seed == n) break;
    m.tried[seed] = 1;
    m.results[seed] = SeedSearch(in.ref_image, in.target, in.spline, m.cx[seed], m.cy[seed],
                                 in.co.search_radius, subset, in.co.subset_radius);
    if (m.results[seed].status == PointStatus::kOk) {
      m.done[seed] = 1;
      queue.push({m.results[seed].zncc, seed});
    }
  }
}

// A second start for point k from each of its trusted 4-neighbours' warps; the best that
// matches replaces its result. False when none matched.
bool Rematch(const FrameInputs& in, std::size_t k, const std::vector<std::uint8_t>& bad,
             ReferenceSubset& local, FrameMatch& m) {
  IcgnResult best = m.results[k];
  best.zncc = -1.0;
  ForEachEdgeNeighbour(in.grid.cols, in.grid.rows, k, [&](std::size_t q) {
    if (!m.done[q] || bad[q]) return;
    local.Reset(m.cx[k], m.cy[k]);
    const IcgnResult again =
        local.Match(in.spline, Recentred(m.results[q].warp, m.cx[k] - m.cx[q], m.cy[k] - m.cy[q]));
    if (again.status == PointStatus::kOk && again.zncc > best.zncc) best = again;
  });
  if (best.zncc >= 0.0) m.results[k] = best;
  return best.zncc >= 0.0;
}

// The matches that still cannot be trusted get a second start from each of their trusted
// 4-neighbours' warps, keep the best, and are tested again; what fails three rounds is
// reported inconsistent.
void ConsistencyRounds(const FrameInputs& in, FrameMatch& m) {
  const std::size_t n = m.done.size();
  const int cols = in.grid.cols, rows = in.grid.rows;
  std::vector<std::uint8_t> inconsistent(n, 0);
  for (int round = 0; round < 3; ++round) {
    const std::vector<std::uint8_t> bad = Suspicious(cols, rows, m.done, m.results, m.cx, m.cy);
    std::vector<std::size_t> retry;
    for (std::size_t k = 0; k < n; ++k) {
      if (bad[k]) retry.push_back(k);
    }
    if (retry.empty()) break;
#pragma omp parallel num_threads(in.threads)
    {
      ReferenceSubset local(in.ref, in.icgn);
#pragma omp for schedule(dynamic, 4)
      for (std::size_t b = 0; b < retry.size(); ++b)
        inconsistent[retry[b]] = !Rematch(in, retry[b], bad, local, m);
    }
    if (round == 2) {
      const std::vector<std::uint8_t> still = Suspicious(cols, rows, m.done, m.results, m.cx, m.cy);
      for (std::size_t k = 0; k < n; ++k) inconsistent[k] = inconsistent[k] || still[k];
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (inconsistent[k] && m.done[k]) {
      m.done[k] = 0;
      m.results[k].status = PointStatus::kInconsistent;
      m.tried[k] = 1;
    }
  }
}

}  // namespace

void MatchFrame(const FrameInputs& in, const std::vector<Warp>& warps,
                const std::vector<std::uint8_t>& have, FrameMatch& m) {
  std::fill(m.results.begin(), m.results.end(), IcgnResult{});
  std::fill(m.done.begin(), m.done.end(), 0);
  std::fill(m.tried.begin(), m.tried.end(), 0);
  FromPreviousWarps(in, warps, have, m);
  Propagate(in, m);
  ConsistencyRounds(in, m);
}

}  // namespace rocklab::dic
