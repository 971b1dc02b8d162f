#include "dic/crack.hpp"

#include <algorithm>
#include <cmath>

namespace rocklab::dic {

namespace {

bool LostCorrelation(PointStatus s) {
  return s == PointStatus::kLowCorrelation || s == PointStatus::kNotConverged || s == PointStatus::kLost;
}

double Median(std::vector<double>& v) {
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

CrackResult DetectCrack(const TrackResult& t, const CrackDetectOptions& o) {
  const std::size_t n = t.points();
  const auto frames = static_cast<std::size_t>(t.frames);
  CrackResult c;
  c.flagged.assign(n * frames, 0);
  c.longest.assign(frames, 0.0);
  if (!o.enabled) return c;
  const int cols = t.cols, rows = t.rows;
  const auto index = [cols](int i, int j) { return static_cast<std::size_t>(j) * cols + i; };
  std::vector<double> du(n), dv(n);
  std::vector<std::uint8_t> pair(n);
  std::vector<double> window_u, window_v;
  for (std::size_t f = 1; f < frames; ++f) {
    const std::size_t base = f * n;
    std::uint8_t* flag = c.flagged.data() + base;
    const auto ok = [&](std::size_t k) { return t.status[base + k] == PointStatus::kOk; };
    std::vector<double> residual;
    for (std::size_t k = 0; k < n; ++k) {
      if (t.in_roi[k] && ok(k)) residual.push_back(1.0 - t.zncc[base + k]);
    }
    const double typical = residual.empty() ? 0.0 : Median(residual);
    for (std::size_t k = 0; k < n; ++k) {
      const bool reference_ok = t.in_roi[k] && t.status[k] == PointStatus::kOk;
      const bool torn = ok(k) && 1.0 - t.zncc[base + k] > std::max(o.decorrelation * typical, o.min_decorrelation);
      flag[k] = reference_ok && (LostCorrelation(t.status[base + k]) || torn);
    }
    // Neighbour differences along x (di = 1) and along y (dj = 1).
    for (int dir = 0; dir < 2; ++dir) {
      const int di = dir == 0 ? 1 : 0, dj = 1 - di;
      for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < cols; ++i) {
          const std::size_t k = index(i, j);
          pair[k] = 0;
          if (i + di >= cols || j + dj >= rows) continue;
          const std::size_t q = index(i + di, j + dj);
          if (!ok(k) || !ok(q)) continue;
          pair[k] = 1;
          du[k] = t.u[base + q] - t.u[base + k];
          dv[k] = t.v[base + q] - t.v[base + k];
        }
      }
      // Each difference against the median of its 11 x 5 neighbourhood along the direction.
      const int along = 5, across = 2;
      for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < cols; ++i) {
          const std::size_t k = index(i, j);
          if (!pair[k]) continue;
          window_u.clear();
          window_v.clear();
          for (int a = -along; a <= along; ++a) {
            for (int b = -across; b <= across; ++b) {
              const int ii = i + (dir == 0 ? a : b), jj = j + (dir == 0 ? b : a);
              if (ii < 0 || jj < 0 || ii >= cols || jj >= rows) continue;
              const std::size_t q = index(ii, jj);
              if (!pair[q]) continue;
              window_u.push_back(du[q]);
              window_v.push_back(dv[q]);
            }
          }
          if (window_u.size() < 5) continue;
          const double ju = std::abs(du[k] - Median(window_u)), jv = std::abs(dv[k] - Median(window_v));
          if (std::max(ju, jv) > o.jump) {
            flag[k] = 1;
            flag[index(i + di, j + dj)] = 1;
          }
        }
      }
    }
    // The largest 8-connected cluster of flagged points, by extent.
    std::vector<std::uint8_t> seen(n, 0);
    std::vector<std::size_t> stack;
    double longest = 0.0;
    std::size_t longest_points = 0;
    for (std::size_t s = 0; s < n; ++s) {
      if (!flag[s] || seen[s]) continue;
      double x0 = t.x[s], x1 = t.x[s], y0 = t.y[s], y1 = t.y[s];
      std::size_t count = 0;
      stack.assign(1, s);
      seen[s] = 1;
      while (!stack.empty()) {
        const std::size_t k = stack.back();
        stack.pop_back();
        ++count;
        x0 = std::min(x0, t.x[k]);
        x1 = std::max(x1, t.x[k]);
        y0 = std::min(y0, t.y[k]);
        y1 = std::max(y1, t.y[k]);
        const int i = static_cast<int>(k % static_cast<std::size_t>(cols)), j = static_cast<int>(k / static_cast<std::size_t>(cols));
        for (int b = -1; b <= 1; ++b) {
          for (int a = -1; a <= 1; ++a) {
            const int ii = i + a, jj = j + b;
            if (ii < 0 || jj < 0 || ii >= cols || jj >= rows) continue;
            const std::size_t q = index(ii, jj);
            if (flag[q] && !seen[q]) {
              seen[q] = 1;
              stack.push_back(q);
            }
          }
        }
      }
      const double extent = std::hypot(x1 - x0, y1 - y0);
      if (extent > longest) {
        longest = extent;
        longest_points = count;
      }
    }
    c.longest[f] = longest;
    if (!c.onset_frame && longest >= o.min_length) {
      c.onset_frame = static_cast<int>(f);
      c.onset_points = longest_points;
      c.onset_length = longest;
    }
  }
  return c;
}

}  // namespace rocklab::dic
