#include "dic/crack.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "dic/median_test.hpp"

namespace rocklab::dic {

namespace {

bool LostCorrelation(PointStatus s) {
  return s == PointStatus::kLowCorrelation || s == PointStatus::kNotConverged ||
         s == PointStatus::kLost || s == PointStatus::kInconsistent;
}

// The jump across the pair of grid points (i, j) and (i + di, j + dj): u and v extrapolated to
// the pair's midpoint by the quadratic through the three points on each side, the left value
// less the right. A field smooth to its third derivative gives (noise and a third-order
// remainder) alike across the whole neighbourhood; a crack between the two gives its opening.
// Weights of f(-2), f(-1), f(0) at +1/2: 3/8, -5/4, 15/8 (Lagrange), mirrored on the right.
std::optional<double> Jump(const TrackResult& t, std::size_t base, const std::uint8_t* usable,
                           int i, int j, int di, int dj) {
  constexpr double w[3] = {0.375, -1.25, 1.875};
  double du = 0.0, dv = 0.0;
  for (int s = 0; s < 3; ++s) {
    const int li = i - (2 - s) * di, lj = j - (2 - s) * dj;  // left: i-2, i-1, i
    const int ri = i + (3 - s) * di, rj = j + (3 - s) * dj;  // right: i+3, i+2, i+1
    if (li < 0 || lj < 0 || ri >= t.cols || rj >= t.rows) return std::nullopt;
    const std::size_t l = base + static_cast<std::size_t>(lj) * static_cast<std::size_t>(t.cols) +
                          static_cast<std::size_t>(li);
    const std::size_t r = base + static_cast<std::size_t>(rj) * static_cast<std::size_t>(t.cols) +
                          static_cast<std::size_t>(ri);
    if (!usable[l - base] || !usable[r - base]) return std::nullopt;
    du += w[s] * (t.u[l] - t.u[r]);
    dv += w[s] * (t.v[l] - t.v[r]);
  }
  return std::hypot(du, dv);
}

// Pairs whose jump stands out: above `jump` px and above `jump_sigmas` robust standard
// deviations (1.4826 x the median absolute deviation) of the jumps over the 11 x 5 pairs
// around it along the pair's direction, with a pair beside it that does too. Both ends of such
// a pair are flagged.
void FlagJumps(const TrackResult& t, const CrackDetectOptions& o, std::size_t base,
               const std::uint8_t* usable, std::uint8_t* flag, std::vector<double>& jump,
               std::vector<double>& window) {
  const int cols = t.cols, rows = t.rows;
  const auto index = [cols](int i, int j) {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(cols) +
           static_cast<std::size_t>(i);
  };
  for (int dir = 0; dir < 2; ++dir) {
    const int di = dir == 0 ? 1 : 0, dj = 1 - di;
    std::vector<std::uint8_t> raw(jump.size(), 0);
    for (int j = 0; j < rows; ++j) {
      for (int i = 0; i < cols; ++i)
        jump[index(i, j)] = Jump(t, base, usable, i, j, di, dj).value_or(-1.0);
    }
    const int along = 5, across = 2;
    for (int j = 0; j < rows; ++j) {
      for (int i = 0; i < cols; ++i) {
        const double here = jump[index(i, j)];
        if (!(here > o.jump)) continue;
        window.clear();
        for (int a = -along; a <= along; ++a) {
          for (int b = -across; b <= across; ++b) {
            const int ii = i + (dir == 0 ? a : b), jj = j + (dir == 0 ? b : a);
            if (ii < 0 || jj < 0 || ii >= cols || jj >= rows || jump[index(ii, jj)] < 0) continue;
            window.push_back(jump[index(ii, jj)]);
          }
        }
        if (window.size() < 9) continue;
        const double median = MedianInPlace(window);
        for (double& v : window) v = std::abs(v - median);
        const double sigma = 1.4826 * MedianInPlace(window);
        raw[index(i, j)] = here - median > o.jump_sigmas * sigma;
      }
    }
    // A crack runs on: a jump counts when a pair beside it across the line of pairs (one row or
    // column over, within one place along) jumps too; a wrong point's jumps stay in its row.
    for (int j = 0; j < rows; ++j) {
      for (int i = 0; i < cols; ++i) {
        if (!raw[index(i, j)]) continue;
        bool beside = false;
        for (int side : {-1, 1}) {
          for (int a = -1; a <= 1 && !beside; ++a) {
            const int ii = i + (dir == 0 ? a : side), jj = j + (dir == 0 ? side : a);
            beside = ii >= 0 && jj >= 0 && ii < cols && jj < rows && raw[index(ii, jj)];
          }
        }
        if (beside) {
          flag[index(i, j)] = 1;
          flag[index(i + di, j + dj)] = 1;
        }
      }
    }
  }
}

// The normalised median test of Westerweel and Scarano (2005) on every matched point of frame
// `base`: its u and v against the medians of its matched 3 x 3 neighbours, over the median of
// their own departures plus 0.1 px; above 2 the point is no neighbour of its neighbours' field
// (a wrong match that converged). 1: matched and consistent.
std::vector<std::uint8_t> Consistent(const TrackResult& t, std::size_t base) {
  std::vector<std::uint8_t> out(t.points(), 0);
  std::vector<double> nu, nv;
  for (int j = 0; j < t.rows; ++j) {
    for (int i = 0; i < t.cols; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(t.cols) +
                            static_cast<std::size_t>(i);
      if (t.status[base + k] != PointStatus::kOk) continue;
      nu.clear();
      nv.clear();
      ForEachNeighbour(t.cols, t.rows, i, j, [&](std::size_t q, int, int) {
        if (t.status[base + q] != PointStatus::kOk) return;
        nu.push_back(t.u[base + q]);
        nv.push_back(t.v[base + q]);
      });
      out[k] = nu.size() < 3 || (NormalisedMedianResidual(nu, t.u[base + k]) <= 2.0 &&
                                 NormalisedMedianResidual(nv, t.v[base + k]) <= 2.0);
    }
  }
  return out;
}

struct Cluster {
  double extent = 0.0;  // px, its bounding box's diagonal
  std::size_t points = 0;
};

// The largest 8-connected cluster of flagged points, by extent, among those that hold at least
// `min_evidence` points of evidence (a jump or a torn pattern): failed points join a crack's
// cluster, but alone (noise at small subsets, the image's edge) they are not one.
Cluster LargestCrack(const TrackResult& t, const std::uint8_t* flag, const std::uint8_t* evidence,
                     int min_evidence) {
  const int cols = t.cols, rows = t.rows;
  const std::size_t n = t.points();
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<std::size_t> stack;
  Cluster best;
  for (std::size_t s = 0; s < n; ++s) {
    if (!flag[s] || seen[s]) continue;
    double x0 = t.x[s], x1 = t.x[s], y0 = t.y[s], y1 = t.y[s];
    Cluster here;
    int proof = 0;
    stack.assign(1, s);
    seen[s] = 1;
    while (!stack.empty()) {
      const std::size_t k = stack.back();
      stack.pop_back();
      ++here.points;
      proof += evidence[k];
      x0 = std::min(x0, t.x[k]);
      x1 = std::max(x1, t.x[k]);
      y0 = std::min(y0, t.y[k]);
      y1 = std::max(y1, t.y[k]);
      const int i = static_cast<int>(k % static_cast<std::size_t>(cols)),
                j = static_cast<int>(k / static_cast<std::size_t>(cols));
      for (int b = -1; b <= 1; ++b) {
        for (int a = -1; a <= 1; ++a) {
          const int ii = i + a, jj = j + b;
          if (ii < 0 || jj < 0 || ii >= cols || jj >= rows) continue;
          const std::size_t q = static_cast<std::size_t>(jj) * static_cast<std::size_t>(cols) +
                                static_cast<std::size_t>(ii);
          if (flag[q] && !seen[q]) {
            seen[q] = 1;
            stack.push_back(q);
          }
        }
      }
    }
    here.extent = std::hypot(x1 - x0, y1 - y0);
    if (proof >= min_evidence && here.extent > best.extent) best = here;
  }
  return best;
}

}  // namespace

CrackResult DetectCrack(const TrackResult& t, const CrackDetectOptions& o) {
  const std::size_t n = t.points();
  const auto frames = static_cast<std::size_t>(t.frames);
  CrackResult c;
  c.flagged.assign(n * frames, 0);
  c.longest.assign(frames, 0.0);
  if (!o.enabled) return c;
  std::vector<double> jump(n), spread;
  std::vector<std::uint8_t> jumped(n), evidence(n);
  for (std::size_t f = 1; f < frames; ++f) {
    const std::size_t base = f * n;
    std::uint8_t* flag = c.flagged.data() + base;
    const auto ok = [&](std::size_t k) { return t.status[base + k] == PointStatus::kOk; };
    std::vector<double> residual;
    for (std::size_t k = 0; k < n; ++k) {
      if (t.in_roi[k] && ok(k)) residual.push_back(1.0 - t.zncc[base + k]);
    }
    const double typical = residual.empty() ? 0.0 : MedianInPlace(residual);
    const double torn_level = std::max(o.decorrelation * typical, o.min_decorrelation);
    const std::vector<std::uint8_t> consistent = Consistent(t, base);
    std::fill(jumped.begin(), jumped.end(), 0);
    FlagJumps(t, o, base, consistent.data(), jumped.data(), jump, spread);
    for (std::size_t k = 0; k < n; ++k) {
      const bool reference_ok = t.in_roi[k] && t.status[k] == PointStatus::kOk;
      const bool matched = ok(k) || t.status[base + k] == PointStatus::kInconsistent;
      const bool torn = matched && 1.0 - t.zncc[base + k] > torn_level;
      const bool wrong = ok(k) && !consistent[k];
      flag[k] = reference_ok && (LostCorrelation(t.status[base + k]) || torn || jumped[k] || wrong);
    }
    for (std::size_t k = 0; k < n; ++k) {
      const bool matched = ok(k) || t.status[base + k] == PointStatus::kInconsistent;
      evidence[k] = flag[k] && (jumped[k] || (matched && 1.0 - t.zncc[base + k] > torn_level));
    }
    const Cluster longest = LargestCrack(t, flag, evidence.data(), o.min_evidence);
    c.longest[f] = longest.extent;
    if (!c.onset_frame && longest.extent >= o.min_length) {
      c.onset_frame = static_cast<int>(f);
      c.onset_points = longest.points;
      c.onset_length = longest.extent;
    }
  }
  return c;
}

}  // namespace rocklab::dic
