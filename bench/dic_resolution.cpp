// The DIC Challenge 2.0 trade (Reu et al. 2022): spatial resolution against the noise floor, for
// subset radius and shape function. For each, the tracker runs on a sinusoidal displacement
// u = A sin(2 pi x / P) (A = 0.5 px, the star's amplitude) at periods P from 12 to 300 px, and the
// amplitude it returns is the least-squares fit of a sin + b cos + c over its valid points; the
// resolution is the period at which 90 % of A survives (linear between the two periods around
// it). The noise floor is the standard deviation of u over a 0.3 px translation with the same
// noise. Frames: 384 px, 12-bit (noise 2 grey levels), step 4 px, the tracker's defaults else.
// A good default sits on the front: no other setting both resolves finer and is quieter. The
// cost is the third axis: CPU time per point on one thread (median of three translation runs),
// and the table marks each setting's place on the two fronts, (P90, noise) and (P90, noise,
// time): a setting is on a front when no other is at least as good on each axis and better on one.
// Usage: dic_resolution (a table on stdout; scripts/bench.sh writes docs/bench/dic_resolution.txt).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "dic/speckle.hpp"
#include "dic/tracker.hpp"

namespace {

using rocklab::dic::DicConfig;
using rocklab::dic::Image;
using rocklab::dic::PointStatus;

DicConfig Config(int radius, int order) {
  DicConfig c;
  c.images.frame_rate = 1e5;
  c.roi.shape = rocklab::dic::RoiShape::kRectangle;
  c.roi.corner = {42, 42};
  c.roi.size = {300, 300};
  c.correlation.subset_radius = radius;
  c.correlation.shape_function =
      order == 2 ? rocklab::dic::ShapeFunction::kQuadratic : rocklab::dic::ShapeFunction::kAffine;
  c.correlation.step = 4;
  c.crack.enabled = false;
  c.correlation.threads = 1;
  return c;
}

rocklab::dic::TrackResult Run(const DicConfig& c, const rocklab::dic::SpecklePattern& p,
                              const rocklab::dic::DisplacementField& u) {
  const std::vector<Image> frames = {p.Render(rocklab::dic::Translation(0, 0)), p.Render(u, 1)};
  rocklab::core::NullProgress progress;
  return rocklab::dic::Track(c, frames, progress);
}

// The amplitude of the period-P sinusoid in the tracked u, over A.
double Survival(const DicConfig& c, const rocklab::dic::SpecklePattern& p, double period) {
  const double a = 0.5;
  const rocklab::dic::TrackResult r = Run(c, p, rocklab::dic::Sinusoid(a, period));
  const std::size_t n = r.points();
  Eigen::MatrixXd m(static_cast<Eigen::Index>(n), 3);
  Eigen::VectorXd y(static_cast<Eigen::Index>(n));
  Eigen::Index rows = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!r.in_roi[k] || r.status[n + k] != PointStatus::kOk) continue;
    const double w = 2 * std::numbers::pi * r.x[k] / period;
    m.row(rows) << std::sin(w), std::cos(w), 1.0;
    y(rows++) = r.u[n + k];
  }
  if (rows < 10) return 0.0;
  const Eigen::Vector3d fit = m.topRows(rows).colPivHouseholderQr().solve(y.head(rows));
  return std::hypot(fit(0), fit(1)) / a;
}

double NoiseFloor(const DicConfig& c, const rocklab::dic::SpecklePattern& p) {
  const rocklab::dic::TrackResult r = Run(c, p, rocklab::dic::Translation(0.3, 0.0));
  const std::size_t n = r.points();
  double sum = 0, sum2 = 0;
  int count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!r.in_roi[k] || r.status[n + k] != PointStatus::kOk) continue;
    sum += r.u[n + k];
    sum2 += r.u[n + k] * r.u[n + k];
    ++count;
  }
  const double mean = sum / count;
  return std::sqrt(std::max(0.0, sum2 / count - mean * mean));
}

// CPU microseconds a point of the translation run, median of three.
double MicrosecondsPerPoint(const DicConfig& c, const rocklab::dic::SpecklePattern& p) {
  const std::vector<Image> frames = {p.Render(rocklab::dic::Translation(0, 0)),
                                     p.Render(rocklab::dic::Translation(0.3, 0.0), 1)};
  std::vector<double> t;
  std::size_t points = 0;
  for (int rep = 0; rep < 3; ++rep) {
    rocklab::core::NullProgress progress;
    const std::clock_t start = std::clock();
    const rocklab::dic::TrackResult r = rocklab::dic::Track(c, frames, progress);
    t.push_back(static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC);
    points = static_cast<std::size_t>(std::count(r.in_roi.begin(), r.in_roi.end(), 1));
  }
  std::sort(t.begin(), t.end());
  return 1e6 * t[1] / static_cast<double>(points);
}

struct Row {
  int radius, order;
  double p90, floor, us;
  std::vector<double> at;
};

// Whether no other row is at least as good on every axis (P90, noise, and time when `timed`)
// and better on one.
bool OnFront(const std::vector<Row>& rows, const Row& r, bool timed) {
  for (const Row& o : rows) {
    const bool no_worse = o.p90 <= r.p90 && o.floor <= r.floor && (!timed || o.us <= r.us);
    const bool better = o.p90 < r.p90 || o.floor < r.floor || (timed && o.us < r.us);
    if (&o != &r && no_worse && better) return false;
  }
  return true;
}

}  // namespace

int main() {
  rocklab::dic::SpeckleOptions o;
  o.width = o.height = 384;
  o.bit_depth = 16;
  o.full_scale = 4095;
  o.noise = 2.0;
  o.supersample = 3;
  const rocklab::dic::SpecklePattern pattern(o);
  const std::vector<double> periods = {12, 16,  20,  25,  30,  40,  50, 65,
                                       80, 100, 130, 160, 200, 250, 300};
  std::printf(
      "DIC spatial resolution against noise floor (12-bit, noise 2, A = 0.5 px, step 4; CPU time "
      "on one thread)\n");
  std::vector<Row> rows;
  for (int order : {1, 2}) {
    for (int radius : {5, 7, 10, 15, 20}) {
      const DicConfig c = Config(radius, order);
      // P90: above the last period that keeps less than 90 % (short periods alias on the grid and
      // can read anything), linear between it and the next.
      std::vector<double> s;
      for (double p : periods) s.push_back(Survival(c, pattern, p));
      double p90 = -1;
      for (std::size_t i = periods.size(); i-- > 0;) {
        if (s[i] >= 0.9) continue;
        if (i + 1 < periods.size())
          p90 = periods[i] + (0.9 - s[i]) * (periods[i + 1] - periods[i]) / (s[i + 1] - s[i]);
        break;
      }
      if (p90 < 0 && s.back() >= 0.9) p90 = periods.front();
      if (p90 < 0) p90 = 1e9;  // beyond the longest period
      Row row{radius, order, p90, NoiseFloor(c, pattern), MicrosecondsPerPoint(c, pattern), {}};
      for (double p : {30.0, 60.0, 120.0}) row.at.push_back(Survival(c, pattern, p));
      rows.push_back(row);
    }
  }
  std::printf(
      "| subset radius | shape | P90 (px) | noise floor (px) | survival at 30 / 60 / 120 px | CPU "
      "us/point | on the front: P90-noise / with time |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    const std::string p90 = r.p90 > 1e8 ? "> 300"
                            : r.p90 <= periods.front()
                                ? "<= 12"
                                : std::to_string(static_cast<int>(std::lround(r.p90)));
    std::printf("| %d | %s | %s | %.4f | %.2f / %.2f / %.2f | %.1f | %s / %s |\n", r.radius,
                r.order == 1 ? "affine" : "quadratic", p90.c_str(), r.floor, r.at[0], r.at[1],
                r.at[2], r.us, OnFront(rows, r, false) ? "yes" : "no",
                OnFront(rows, r, true) ? "yes" : "no");
  }
  return 0;
}
