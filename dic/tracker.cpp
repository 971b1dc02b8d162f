#include "dic/tracker.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <queue>

#include "core/error.hpp"
#include "dic/bspline.hpp"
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

void CheckGeometry(const DicConfig& c, const Image& frame) {
  const auto [x0, y0, x1, y1] = c.roi.BoundingBox();
  if (x1 < 0 || y1 < 0 || x0 > frame.width - 1 || y0 > frame.height - 1) {
    throw core::InputError(
        core::Error{core::Location{{}, 0, 0, "roi"},
                    fmt::format("the ROI [{}, {}] x [{}, {}] px lies outside the {}x{} px frames",
                                x0, x1, y0, y1, frame.width, frame.height),
                    "an ROI on the specimen in the frames"});
  }
  if (x0 < 0 || y0 < 0 || x1 > frame.width - 1 || y1 > frame.height - 1) {
    throw core::InputError(core::Error{
        core::Location{{}, 0, 0, "roi"},
        fmt::format("the ROI [{}, {}] x [{}, {}] px reaches past the {}x{} px frames (points there "
                    "cannot be tracked)",
                    x0, x1, y0, y1, frame.width, frame.height),
        "an ROI inside the frames"});
  }
  for (const GaugeOptions& g : c.gauge) {
    for (const auto& p : g.points) {
      if (p[0] < x0 || p[1] < y0 || p[0] > x1 || p[1] > y1) {
        throw core::InputError(core::Error{
            core::Location{{}, 0, 0, "gauge"},
            fmt::format(
                "gauge '{}': its point ({}, {}) px lies outside the ROI [{}, {}] x [{}, {}]",
                g.name, p[0], p[1], x0, x1, y0, y1),
            "gauge points on the tracked region"});
      }
    }
  }
  const int side = 2 * c.correlation.subset_radius + 1;
  if (side > x1 - x0 + 1 || side > y1 - y0 + 1) {
    throw core::InputError(
        core::Error{core::Location{{}, 0, 0, "correlation.subset_radius"},
                    fmt::format("subsets of {} px are larger than the ROI ({:.0f} x {:.0f} px)",
                                side, x1 - x0 + 1, y1 - y0 + 1),
                    "a smaller subset_radius or a larger ROI"});
  }
}

// Grid over the ROI's bounding box.
// The grid over the ROI's bounding box, clipped to the frame (no point can be tracked off it).
void BuildGrid(const DicConfig& c, const Image& frame, TrackResult& r) {
  const RoiOptions& roi = c.roi;
  const auto box = roi.BoundingBox();
  const double x0 = std::max(box[0], 0.0), y0 = std::max(box[1], 0.0);
  const double x1 = std::min(box[2], frame.width - 1.0), y1 = std::min(box[3], frame.height - 1.0);
  const double step = c.correlation.step;
  r.step = step;
  r.origin_x = std::ceil(x0);
  r.origin_y = std::ceil(y0);
  r.cols = static_cast<int>(std::floor((x1 - r.origin_x) / step)) + 1;
  r.rows = static_cast<int>(std::floor((y1 - r.origin_y) / step)) + 1;
  for (int j = 0; j < r.rows; ++j) {
    for (int i = 0; i < r.cols; ++i) {
      const double x = r.origin_x + i * step, y = r.origin_y + j * step;
      r.x.push_back(x);
      r.y.push_back(y);
      r.in_roi.push_back(roi.Contains(x, y));
    }
  }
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

}  // namespace

Image Prefiltered(const Image& image, double sigma) {
  if (sigma <= 0) return image;
  Image out = image;
  cv::Mat in(image.height, image.width, CV_32F, const_cast<float*>(image.pixels.data()));
  cv::Mat dst(out.height, out.width, CV_32F, out.pixels.data());
  cv::GaussianBlur(in, dst, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
  return out;
}

// The kernel cv::GaussianBlur takes for Size(0, 0) on float images: 8 sigma + 1 taps, odd.
cv::Mat PrefilterKernel(double sigma) {
  return cv::getGaussianKernel(cvRound(sigma * 8 + 1) | 1, sigma, CV_64F);
}

// How much of the prefiltered noise's variance a subset's sums keep, for u (from the x
// gradients) and v (the y ones): the frame's gradient autocorrelation A(d) weighted by the
// noise's correlation, the kernel's autocorrelation a(dx) a(dy), over A(0): sum_x J(x) n_f(x)
// has variance sigma^2 sum_d a(d) A_J(d). 1 without a prefilter; A over every 4th pixel.
std::array<double, 2> CorrelationShare(const ReferenceFrame& ref, double sigma) {
  if (sigma <= 0) return {1.0, 1.0};
  const cv::Mat k = PrefilterKernel(sigma);
  const int taps = k.rows, half = taps - 1;
  std::vector<double> a(static_cast<std::size_t>(2 * half + 1),
                        0.0);  // the kernel's autocorrelation
  for (int d = -half; d <= half; ++d) {
    for (int i = 0; i < taps; ++i) {
      if (i + d >= 0 && i + d < taps)
        a[static_cast<std::size_t>(d + half)] += k.at<double>(i) * k.at<double>(i + d);
    }
  }
  std::array<double, 2> share{};
  for (int c = 0; c < 2; ++c) {
    const std::vector<double>& g = c == 0 ? ref.gx() : ref.gy();
    double weighted = 0.0, zero = 0.0;
    for (int y = half; y < ref.height() - half; y += 4) {
      for (int x = half; x < ref.width() - half; x += 4) {
        const double g0 = g[ref.Index(x, y)];
        zero += g0 * g0;
        for (int dy = -half; dy <= half; ++dy) {
          for (int dx = -half; dx <= half; ++dx) {
            weighted += a[static_cast<std::size_t>(dx + half)] *
                        a[static_cast<std::size_t>(dy + half)] * g0 * g[ref.Index(x + dx, y + dy)];
          }
        }
      }
    }
    share[static_cast<std::size_t>(c)] = zero > 0 ? std::clamp(weighted / zero, 0.0, 1.0) : 1.0;
  }
  return share;
}

double PrefilterNoiseGain(double sigma) {
  if (sigma <= 0) return 1.0;
  const cv::Mat k = PrefilterKernel(sigma);
  return k.dot(k);  // separable: the 2-D kernel's sqrt(sum w^2) is the 1-D one's sum w^2
}

std::unique_ptr<Interpolator> MakeInterpolator(const Image& image, Interpolation kind) {
  switch (kind) {
    case Interpolation::kBSpline3:
      return std::make_unique<BSpline3>(image);
    case Interpolation::kBicubic:
      return std::make_unique<Bicubic>(image);
    case Interpolation::kBilinear:
      return std::make_unique<Bilinear>(image);
    case Interpolation::kBSpline5:
      break;
  }
  return std::make_unique<BSpline5>(image);
}

// Marks the points whose subset cannot exist in the reference (out for good); InputError, naming
// the key to change, when no point of the ROI is left.
void ProbeReference(const CorrelationOptions& co, const Image& frame, const ReferenceFrame& ref,
                    const IcgnOptions& icgn, TrackResult& r) {
  const std::size_t n = r.points();
  ReferenceSubset probe(ref, icgn);
  for (std::size_t k = 0; k < n; ++k) {
    if (!r.in_roi[k]) continue;
    probe.Reset(static_cast<int>(r.x[k]), static_cast<int>(r.y[k]));
    if (probe.status() != PointStatus::kOk) r.status[k] = probe.status();
  }
  std::size_t usable = 0, in_roi = 0, outside = 0;
  for (std::size_t k = 0; k < n; ++k) {
    in_roi += r.in_roi[k];
    usable += r.in_roi[k] && r.status[k] == PointStatus::kOk;
    outside += r.in_roi[k] && r.status[k] == PointStatus::kOutsideImage;
  }
  if (in_roi == 0) {
    throw core::InputError(core::Error{
        core::Location{{}, 0, 0, "correlation.step"},
        fmt::format("correlation.step = {} px puts no grid point inside the ROI", co.step),
        "a step smaller than the ROI"});
  }
  if (usable == 0 && outside == in_roi) {
    throw core::InputError(core::Error{
        core::Location{{}, 0, 0, "correlation.subset_radius"},
        fmt::format("no subset of correlation.subset_radius = {} px about the ROI's {} points fits "
                    "inside the {} x {} px frame",
                    co.subset_radius, in_roi, frame.width, frame.height),
        "a smaller subset, or an ROI away from the frame's edges"});
  }
  if (usable == 0) {
    throw core::InputError(
        core::Error{core::Location{{}, 0, 0, "roi"},
                    "no point of the ROI has a textured subset inside the reference frame",
                    "a speckled specimen in the ROI (an untextured image cannot be correlated)"});
  }
}

// A gauge's strain in one frame: the mean strain along an area's longer side over its valid
// points, or a line's change of length between the matched grid points nearest its ends (NaN
// when there are none).
double GaugeReading(const GaugeOptions& gauge, const TrackResult& r, const StrainField& s,
                    const std::vector<double>& u, const std::vector<double>& v,
                    const std::vector<std::uint8_t>& ok) {
  const std::size_t n = r.points();
  if (gauge.kind == GaugeKind::kArea) {
    // Mean strain along the gauge's longer side over the valid points inside the rectangle.
    const double ax = std::min(gauge.points[0][0], gauge.points[1][0]),
                 bx = std::max(gauge.points[0][0], gauge.points[1][0]);
    const double ay = std::min(gauge.points[0][1], gauge.points[1][1]),
                 by = std::max(gauge.points[0][1], gauge.points[1][1]);
    const bool along_x = bx - ax >= by - ay;
    double sum = 0;
    int count = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (!s.valid[k] || r.x[k] < ax || r.x[k] > bx || r.y[k] < ay || r.y[k] > by) continue;
      sum += along_x ? s.exx[k] : s.eyy[k];
      ++count;
    }
    return count > 0 ? sum / count : std::nan("");
  } else {
    // Virtual extensometer: change of length between the grid points nearest the two ends.
    std::size_t ends[2] = {n, n};
    for (int e = 0; e < 2; ++e) {
      double best = 1e300;
      for (std::size_t k = 0; k < n; ++k) {
        if (!ok[k]) continue;
        const double d = std::hypot(r.x[k] - gauge.points[static_cast<std::size_t>(e)][0],
                                    r.y[k] - gauge.points[static_cast<std::size_t>(e)][1]);
        if (d < best) {
          best = d;
          ends[e] = k;
        }
      }
    }
    if (ends[0] == n || ends[1] == n || ends[0] == ends[1]) return std::nan("");
    const double l0 = std::hypot(r.x[ends[1]] - r.x[ends[0]], r.y[ends[1]] - r.y[ends[0]]);
    const double l = std::hypot(r.x[ends[1]] + u[ends[1]] - r.x[ends[0]] - u[ends[0]],
                                r.y[ends[1]] + v[ends[1]] - r.y[ends[0]] - v[ends[0]]);
    return (l - l0) / l0;
  }
}

// Each frame's strains (config.strain) from its matched points, and the gauges' readings.
void StrainsAndGauges(const DicConfig& config, TrackResult& r) {
  const std::size_t n = r.points();
  const std::size_t total = n * static_cast<std::size_t>(r.frames);
  r.strain_measure = config.strain.measure;
  r.exx.assign(total, 0.0);
  r.eyy.assign(total, 0.0);
  r.exy.assign(total, 0.0);
  r.e1.assign(total, 0.0);
  r.e2.assign(total, 0.0);
  r.valid.assign(total, 0);
  r.gauges.assign(config.gauge.size(),
                  std::vector<double>(static_cast<std::size_t>(r.frames), 0.0));
  for (int f = 0; f < r.frames; ++f) {
    const std::size_t base = static_cast<std::size_t>(f) * n;
    std::vector<double> u(r.u.begin() + static_cast<std::ptrdiff_t>(base),
                          r.u.begin() + static_cast<std::ptrdiff_t>(base + n));
    std::vector<double> v(r.v.begin() + static_cast<std::ptrdiff_t>(base),
                          r.v.begin() + static_cast<std::ptrdiff_t>(base + n));
    std::vector<std::uint8_t> ok(n);
    for (std::size_t k = 0; k < n; ++k)
      ok[k] = r.in_roi[k] && r.status[base + k] == PointStatus::kOk;
    const StrainField s =
        LocalStrain(r.cols, r.rows, r.step, u, v, ok, config.strain.window, config.strain.measure);
    for (std::size_t k = 0; k < n; ++k) {
      r.exx[base + k] = s.exx[k];
      r.eyy[base + k] = s.eyy[k];
      r.exy[base + k] = s.exy[k];
      r.e1[base + k] = s.e1[k];
      r.e2[base + k] = s.e2[k];
      r.valid[base + k] = s.valid[k];
    }
    for (std::size_t g = 0; g < config.gauge.size(); ++g) {
      r.gauges[g][static_cast<std::size_t>(f)] = GaugeReading(config.gauge[g], r, s, u, v, ok);
    }
  }
}

// The frame's noise from its matches' residuals (2 sigma_f^2, sigma_f the prefiltered
// frames' noise, sigma_f = gain x the camera's white noise sigma), and each match's
// uncertainty: the prefilter's correlation gives back what it took, sum J e has variance
// sigma^2 sum J^2 for J smooth over the kernel, so cov(p) = 2 sigma^2 H^-1, less what the
// gradients' own correlation keeps of it (CorrelationShare).
void NoiseAndUncertainty(int f, const std::vector<std::uint8_t>& done,
                         const std::vector<IcgnResult>& results, double noise_gain,
                         const std::array<double, 2>& share, TrackResult& r) {
  const std::size_t n = r.points(), base = static_cast<std::size_t>(f) * n;
  std::vector<double> residuals;
  for (std::size_t k = 0; k < n; ++k) {
    if (done[k]) residuals.push_back(results[k].residual_variance);
  }
  const double sigma =
      residuals.empty() ? 0.0 : std::sqrt(0.5 * MedianInPlace(residuals)) / noise_gain;
  r.noise[static_cast<std::size_t>(f)] = sigma;
  for (std::size_t k = 0; k < n; ++k) {
    if (!done[k]) continue;
    r.sigma_u[base + k] = sigma * std::sqrt(2.0 * share[0] * results[k].h_inv_u);
    r.sigma_v[base + k] = sigma * std::sqrt(2.0 * share[1] * results[k].h_inv_v);
  }
}

TrackResult Track(const DicConfig& config, const std::vector<Image>& raw_frames,
                  core::Progress& progress) {
  ROCKLAB_CHECK(raw_frames.size() >= 2, "Track needs a reference and one more frame");
  CheckGeometry(config, raw_frames[0]);
  TrackResult r;
  BuildGrid(config, raw_frames[0], r);
  const std::size_t n = r.points();
  const auto frames_count = static_cast<int>(raw_frames.size());
  r.frames = frames_count;
  const std::size_t total = n * raw_frames.size();
  r.u.assign(total, 0.0);
  r.v.assign(total, 0.0);
  r.zncc.assign(total, 0.0);
  r.sigma_u.assign(total, 0.0);
  r.sigma_v.assign(total, 0.0);
  r.noise.assign(raw_frames.size(), 0.0);
  const double noise_gain = PrefilterNoiseGain(config.correlation.prefilter_sigma);
  const int threads =
      config.correlation.threads > 0 ? config.correlation.threads : omp_get_max_threads();
  r.status.assign(total, PointStatus::kNotReached);
  r.reference_frame.assign(raw_frames.size(), 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (r.in_roi[k]) {
      r.status[k] = PointStatus::kOk;
      r.zncc[k] = 1.0;
    }
  }
  const CorrelationOptions& co = config.correlation;
  IcgnOptions icgn;
  icgn.subset_radius = co.subset_radius;
  icgn.shape_order = co.shape_function == ShapeFunction::kQuadratic ? 2 : 1;
  icgn.tolerance = co.tolerance;
  icgn.min_zncc = co.min_zncc;
  // The current reference: frame 0 until an update moves it to a later frame.
  Image cur_image = Prefiltered(raw_frames[0], co.prefilter_sigma);
  auto cur_spline = MakeInterpolator(cur_image, co.interpolation);
  auto cur_ref = std::make_unique<ReferenceFrame>(cur_image, *cur_spline);
  std::array<double, 2> share = CorrelationShare(*cur_ref, co.prefilter_sigma);
  ProbeReference(co, raw_frames[0], *cur_ref, icgn, r);
  progress.Start("dic", static_cast<std::uint64_t>(frames_count - 1));
  // Per point: the warp found last against the current reference (the next frame's start) and
  // whether there is one; the displacement from frame 0 to the current reference; lost points
  // (not matched when the reference moved) cannot be followed any more.
  std::vector<Warp> warps(n), previous(n);
  std::vector<std::uint8_t> have(n, 0), had_previous(n, 0), lost(n, 0);
  std::vector<double> acc_u(n, 0.0), acc_v(n, 0.0);
  int reference_index = 0;
  std::vector<IcgnResult> results(n);
  std::vector<std::uint8_t> done(n), tried(n);
  std::vector<int> cx(n), cy(n);
  std::vector<double> ox(n), oy(n);
  // The target's spline, recomputed in place every frame (swapped with the reference's when the
  // reference moves).
  std::unique_ptr<Interpolator> spline;
  for (int f = 1; f < frames_count; ++f) {
    Image target = Prefiltered(raw_frames[static_cast<std::size_t>(f)], co.prefilter_sigma);
    if (spline) {
      spline->Assign(target);
    } else {
      spline = MakeInterpolator(target, co.interpolation);
    }
    const std::size_t base = static_cast<std::size_t>(f) * n;
    r.reference_frame[static_cast<std::size_t>(f)] = reference_index;
    std::fill(results.begin(), results.end(), IcgnResult{});
    std::fill(done.begin(), done.end(), 0);
    std::fill(tried.begin(), tried.end(), 0);
    // Where point k's subset sits in the current reference: its position there rounded to a
    // pixel, with the remainder carried by the warp.
    for (std::size_t k = 0; k < n; ++k) {
      const double px = r.x[k] + acc_u[k], py = r.y[k] + acc_v[k];
      cx[k] = static_cast<int>(std::lround(px));
      cy[k] = static_cast<int>(std::lround(py));
      ox[k] = px - cx[k];
      oy[k] = py - cy[k];
    }
    const auto trackable = [&](std::size_t k) {
      return r.in_roi[k] && r.status[k] == PointStatus::kOk && !lost[k];
    };
    // Every point with a previous warp starts from it.
#pragma omp parallel num_threads(threads)
    {
      ReferenceSubset subset(*cur_ref, icgn);
#pragma omp for schedule(dynamic, 16)
      for (std::size_t k = 0; k < n; ++k) {
        if (!have[k] || !trackable(k)) continue;
        subset.Reset(cx[k], cy[k]);
        results[k] = subset.Match(*spline, warps[k]);
        done[k] = results[k].status == PointStatus::kOk;
      }
    }
    // A previous warp that led a point astray (a large step) is no start: such points are
    // matched again from their neighbours by the propagation below.
    const std::vector<std::uint8_t> astray = Suspicious(r.cols, r.rows, done, results, cx, cy);
    for (std::size_t k = 0; k < n; ++k) done[k] = done[k] && !astray[k];
    // Reliability-guided propagation into every point not matched yet, from seeds if needed:
    // the best-correlated matched points (a batch of them, highest ZNCC first) hand their
    // warps, re-expanded about each neighbour, to their untried neighbours, which are matched
    // in parallel and join the queue.
    ReferenceSubset subset(*cur_ref, icgn);
    using Entry = std::pair<double, std::size_t>;
    std::priority_queue<Entry> queue;
    for (std::size_t k = 0; k < n; ++k) {
      if (done[k]) queue.push({results[k].zncc, k});
    }
    const double gx = r.origin_x + 0.5 * (r.cols - 1) * r.step,
                 gy = r.origin_y + 0.5 * (r.rows - 1) * r.step;
    std::vector<std::pair<std::size_t, std::size_t>> batch;  // (point, parent)
    for (int seeds = 0; seeds < 64; ++seeds) {
      while (!queue.empty()) {
        batch.clear();
        for (int popped = 0; popped < kBatch && !queue.empty(); ++popped) {
          const std::size_t k = queue.top().second;
          queue.pop();
          const int i = static_cast<int>(k % static_cast<std::size_t>(r.cols));
          const int j = static_cast<int>(k / static_cast<std::size_t>(r.cols));
          const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
          for (int d = 0; d < 4; ++d) {
            const int ni = i + di[d], nj = j + dj[d];
            if (ni < 0 || nj < 0 || ni >= r.cols || nj >= r.rows) continue;
            const std::size_t q = static_cast<std::size_t>(nj) * r.cols + ni;
            if (done[q] || tried[q] || !trackable(q)) continue;
            tried[q] = 1;
            batch.push_back({q, k});
          }
        }
#pragma omp parallel num_threads(threads)
        {
          ReferenceSubset local(*cur_ref, icgn);
#pragma omp for schedule(dynamic, 4)
          for (std::size_t b = 0; b < batch.size(); ++b) {
            const auto [q, k] = batch[b];
            local.Reset(cx[q], cy[q]);
            results[q] =
                local.Match(*spline, Recentred(results[k].warp, cx[q] - cx[k], cy[q] - cy[k]));
          }
        }
        for (const auto& [q, k] : batch) {
          if (results[q].status != PointStatus::kOk) continue;
          done[q] = 1;
          queue.push({results[q].zncc, q});
        }
      }
      // A new seed: the untried trackable point nearest the grid centre.
      std::size_t seed = n;
      double best = 1e300;
      for (std::size_t k = 0; k < n; ++k) {
        if (done[k] || tried[k] || !trackable(k)) continue;
        const double d = (r.x[k] - gx) * (r.x[k] - gx) + (r.y[k] - gy) * (r.y[k] - gy);
        if (d < best) {
          best = d;
          seed = k;
        }
      }
      if (seed == n) break;
      tried[seed] = 1;
      results[seed] = SeedSearch(cur_image, target, *spline, cx[seed], cy[seed], co.search_radius,
                                 subset, co.subset_radius);
      if (results[seed].status == PointStatus::kOk) {
        done[seed] = 1;
        queue.push({results[seed].zncc, seed});
      }
    }
    // The matches that still cannot be trusted get a second start from each of their trusted
    // 4-neighbours' warps, keep the best, and are tested again; what fails three rounds is
    // reported inconsistent.
    std::vector<std::uint8_t> inconsistent(n, 0);
    for (int round = 0; round < 3; ++round) {
      const std::vector<std::uint8_t> bad = Suspicious(r.cols, r.rows, done, results, cx, cy);
      std::vector<std::size_t> retry;
      for (std::size_t k = 0; k < n; ++k) {
        if (bad[k]) retry.push_back(k);
      }
      if (retry.empty()) break;
#pragma omp parallel num_threads(threads)
      {
        ReferenceSubset local(*cur_ref, icgn);
#pragma omp for schedule(dynamic, 4)
        for (std::size_t b = 0; b < retry.size(); ++b) {
          const std::size_t k = retry[b];
          const int i = static_cast<int>(k % static_cast<std::size_t>(r.cols)),
                    j = static_cast<int>(k / static_cast<std::size_t>(r.cols));
          IcgnResult best = results[k];
          best.zncc = -1.0;
          const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
          for (int d = 0; d < 4; ++d) {
            const int ni = i + di[d], nj = j + dj[d];
            if (ni < 0 || nj < 0 || ni >= r.cols || nj >= r.rows) continue;
            const std::size_t q = static_cast<std::size_t>(nj) * static_cast<std::size_t>(r.cols) +
                                  static_cast<std::size_t>(ni);
            if (!done[q] || bad[q]) continue;
            local.Reset(cx[k], cy[k]);
            const IcgnResult again =
                local.Match(*spline, Recentred(results[q].warp, cx[k] - cx[q], cy[k] - cy[q]));
            if (again.status == PointStatus::kOk && again.zncc > best.zncc) best = again;
          }
          if (best.zncc >= 0.0) results[k] = best;
          inconsistent[k] = best.zncc < 0.0;
        }
      }
      if (round == 2) {
        const std::vector<std::uint8_t> still = Suspicious(r.cols, r.rows, done, results, cx, cy);
        for (std::size_t k = 0; k < n; ++k) inconsistent[k] = inconsistent[k] || still[k];
      }
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (inconsistent[k] && done[k]) {
        done[k] = 0;
        results[k].status = PointStatus::kInconsistent;
        tried[k] = 1;
      }
    }
    NoiseAndUncertainty(f, done, results, noise_gain, share, r);
    std::vector<double> matched_zncc;
    for (std::size_t k = 0; k < n; ++k) {
      if (!r.in_roi[k]) continue;
      if (r.status[k] != PointStatus::kOk) {
        r.status[base + k] = r.status[k];
        continue;
      }
      r.status[base + k] = done[k] ? PointStatus::kOk
                                   : (lost[k]                 ? PointStatus::kLost
                                      : (tried[k] || have[k]) ? results[k].status
                                                              : PointStatus::kNotReached);
      r.zncc[base + k] = results[k].zncc;
      if (!done[k]) continue;
      // The displacement of the material point itself, at its offset inside the subset.
      const Warp at = Recentred(results[k].warp, ox[k], oy[k]);
      r.u[base + k] = acc_u[k] + at.u;
      r.v[base + k] = acc_v[k] + at.v;
      matched_zncc.push_back(results[k].zncc);
    }
    // Move the reference to this frame: every frame (incremental), or when the median ZNCC
    // against the current reference fell below the threshold (auto).
    bool update = co.reference == ReferencePolicy::kIncremental;
    if (co.reference == ReferencePolicy::kAuto && !matched_zncc.empty() && f + 1 < frames_count) {
      auto mid = matched_zncc.begin() + static_cast<std::ptrdiff_t>(matched_zncc.size() / 2);
      std::nth_element(matched_zncc.begin(), mid, matched_zncc.end());
      update = *mid < co.update_zncc;
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (!done[k]) {
        if (update) lost[k] = 1;
        continue;
      }
      const Warp& w = results[k].warp;
      if (update) {
        acc_u[k] = r.u[base + k];
        acc_v[k] = r.v[base + k];
        // The next frame against this one starts from the last frame-to-frame change.
        Warp step;
        if (co.reference == ReferencePolicy::kIncremental) {
          step = w;
        } else if (had_previous[k]) {
          step.u = w.u - previous[k].u;
          step.v = w.v - previous[k].v;
        }
        warps[k] = step;
        had_previous[k] = 0;
      } else {
        previous[k] = w;
        had_previous[k] = 1;
        warps[k] = w;
      }
      have[k] = 1;
    }
    if (update) {
      reference_index = f;
      cur_image = std::move(target);
      std::swap(cur_spline, spline);
      cur_ref = std::make_unique<ReferenceFrame>(cur_image, *cur_spline);
      share = CorrelationShare(*cur_ref, co.prefilter_sigma);
    }
    progress.Advance();
  }
  progress.Finish();
  // A run that matched nothing after the reference is an error, not fields of invalid points
  // (a frame of none, as a shattered specimen's last ones, is not).
  if (std::none_of(r.status.begin() + static_cast<std::ptrdiff_t>(n), r.status.end(),
                   [](PointStatus s) { return s == PointStatus::kOk; })) {
    throw core::NumericalError(
        fmt::format("no point of the ROI was matched in any of the {} frames after the reference "
                    "(correlation.tolerance = {} px, "
                    "min_zncc = {}): set a tolerance IC-GN can reach (1e-4 px), a min_zncc the "
                    "images allow, or frames whose steps "
                    "the search covers",
                    frames_count - 1, co.tolerance, co.min_zncc),
        {1, std::nullopt, std::nullopt, "frame"});
  }

  StrainsAndGauges(config, r);
  return r;
}

}  // namespace rocklab::dic
