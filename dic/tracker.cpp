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
#include "dic/propagation.hpp"

namespace rocklab::dic {

namespace {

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
      const int lag = d + half;  // the index of lag d
      if (i + d >= 0 && i + d < taps)
        a[static_cast<std::size_t>(lag)] += k.at<double>(i) * k.at<double>(i + d);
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
            const int lx = dx + half, ly = dy + half;
            weighted += a[static_cast<std::size_t>(lx)] * a[static_cast<std::size_t>(ly)] * g0 *
                        g[ref.Index(x + dx, y + dy)];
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

namespace {

// A run of Track: the current reference (frame 0 until an update moves it to a later frame) and,
// per point, the warp found last against it (the next frame's start) and whether there is one,
// the displacement from frame 0 to the current reference, and whether it is lost (not matched
// when the reference moved: it cannot be followed any more).
class Tracking {
 public:
  Tracking(const DicConfig& config, const std::vector<Image>& frames, TrackResult& r)
      : co_(config.correlation), frames_(frames), r_(r), n_(r.points()) {
    icgn_.subset_radius = co_.subset_radius;
    icgn_.shape_order = co_.shape_function == ShapeFunction::kQuadratic ? 2 : 1;
    icgn_.tolerance = co_.tolerance;
    icgn_.min_zncc = co_.min_zncc;
    threads_ = co_.threads > 0 ? co_.threads : omp_get_max_threads();
    noise_gain_ = PrefilterNoiseGain(co_.prefilter_sigma);
    ref_image_ = Prefiltered(frames[0], co_.prefilter_sigma);
    ref_spline_ = MakeInterpolator(ref_image_, co_.interpolation);
    ref_ = std::make_unique<ReferenceFrame>(ref_image_, *ref_spline_);
    share_ = CorrelationShare(*ref_, co_.prefilter_sigma);
    ProbeReference(co_, frames[0], *ref_, icgn_, r);
    for (auto* v : {&warps_, &previous_}) v->assign(n_, Warp{});
    for (auto* v : {&have_, &had_previous_, &lost_, &trackable_, &m_.done, &m_.tried})
      v->assign(n_, 0);
    for (auto* v : {&acc_u_, &acc_v_, &ox_, &oy_}) v->assign(n_, 0.0);
    m_.results.resize(n_);
    m_.cx.resize(n_);
    m_.cy.resize(n_);
  }

  // Frame f matched against the current reference, written into the result, and the reference
  // moved to it when the policy says so.
  void Frame(int f) {
    Image target = Prefiltered(frames_[static_cast<std::size_t>(f)], co_.prefilter_sigma);
    if (spline_) {
      spline_->Assign(target);
    } else {
      spline_ = MakeInterpolator(target, co_.interpolation);
    }
    r_.reference_frame[static_cast<std::size_t>(f)] = reference_index_;
    Place();
    const FrameInputs in{*ref_, ref_image_, target, *spline_, icgn_, co_, threads_, r_, trackable_};
    MatchFrame(in, warps_, have_, m_);
    NoiseAndUncertainty(f, m_.done, m_.results, noise_gain_, share_, r_);
    const bool update = Record(f);
    Carry(f, update);
    if (update) {
      reference_index_ = f;
      ref_image_ = std::move(target);
      std::swap(ref_spline_, spline_);
      ref_ = std::make_unique<ReferenceFrame>(ref_image_, *ref_spline_);
      share_ = CorrelationShare(*ref_, co_.prefilter_sigma);
    }
  }

 private:
  // Where point k's subset sits in the current reference: its position there rounded to a
  // pixel, with the remainder carried by the warp; and whether it can be tracked.
  void Place() {
    for (std::size_t k = 0; k < n_; ++k) {
      const double px = r_.x[k] + acc_u_[k], py = r_.y[k] + acc_v_[k];
      m_.cx[k] = static_cast<int>(std::lround(px));
      m_.cy[k] = static_cast<int>(std::lround(py));
      ox_[k] = px - m_.cx[k];
      oy_[k] = py - m_.cy[k];
      trackable_[k] = r_.in_roi[k] && r_.status[k] == PointStatus::kOk && !lost_[k];
    }
  }

  // Frame f's statuses, ZNCC and displacements; whether the reference moves to it: every frame
  // (incremental), or when the median ZNCC against the current reference fell below the
  // threshold (auto).
  bool Record(int f) {
    const std::size_t base = static_cast<std::size_t>(f) * n_;
    std::vector<double> matched_zncc;
    for (std::size_t k = 0; k < n_; ++k) {
      if (!r_.in_roi[k]) continue;
      if (r_.status[k] != PointStatus::kOk) {
        r_.status[base + k] = r_.status[k];
        continue;
      }
      const bool done = m_.done[k];
      r_.status[base + k] = done ? PointStatus::kOk
                                 : (lost_[k]                    ? PointStatus::kLost
                                    : (m_.tried[k] || have_[k]) ? m_.results[k].status
                                                                : PointStatus::kNotReached);
      r_.zncc[base + k] = m_.results[k].zncc;
      if (!done) continue;
      // The displacement of the material point itself, at its offset inside the subset.
      const Warp at = Recentred(m_.results[k].warp, ox_[k], oy_[k]);
      r_.u[base + k] = acc_u_[k] + at.u;
      r_.v[base + k] = acc_v_[k] + at.v;
      matched_zncc.push_back(m_.results[k].zncc);
    }
    if (co_.reference == ReferencePolicy::kIncremental) return true;
    if (co_.reference != ReferencePolicy::kAuto || matched_zncc.empty() || f + 1 >= r_.frames)
      return false;
    auto mid = matched_zncc.begin() + static_cast<std::ptrdiff_t>(matched_zncc.size() / 2);
    std::nth_element(matched_zncc.begin(), mid, matched_zncc.end());
    return *mid < co_.update_zncc;
  }

  // Each point's start for the next frame; on an update, its displacement to the new reference
  // and the last frame-to-frame change as the start (the points not matched are lost).
  void Carry(int f, bool update) {
    const std::size_t base = static_cast<std::size_t>(f) * n_;
    for (std::size_t k = 0; k < n_; ++k) {
      if (!m_.done[k]) {
        if (update) lost_[k] = 1;
        continue;
      }
      const Warp& w = m_.results[k].warp;
      if (update) {
        acc_u_[k] = r_.u[base + k];
        acc_v_[k] = r_.v[base + k];
        Warp step;
        if (co_.reference == ReferencePolicy::kIncremental) {
          step = w;
        } else if (had_previous_[k]) {
          step.u = w.u - previous_[k].u;
          step.v = w.v - previous_[k].v;
        }
        warps_[k] = step;
        had_previous_[k] = 0;
      } else {
        previous_[k] = w;
        had_previous_[k] = 1;
        warps_[k] = w;
      }
      have_[k] = 1;
    }
  }

  const CorrelationOptions& co_;
  const std::vector<Image>& frames_;
  TrackResult& r_;
  std::size_t n_;
  IcgnOptions icgn_;
  int threads_ = 1;
  double noise_gain_ = 1.0;
  Image ref_image_;
  std::unique_ptr<Interpolator> ref_spline_, spline_;  // spline_: the target's, reused
  std::unique_ptr<ReferenceFrame> ref_;
  std::array<double, 2> share_{};
  int reference_index_ = 0;
  std::vector<Warp> warps_, previous_;
  std::vector<std::uint8_t> have_, had_previous_, lost_, trackable_;
  std::vector<double> acc_u_, acc_v_, ox_, oy_;
  FrameMatch m_;
};

// The result's arrays for every point of every frame, frame 0 matched to itself.
void AllocateResult(std::size_t frames, TrackResult& r) {
  const std::size_t n = r.points(), total = n * frames;
  r.frames = static_cast<int>(frames);
  for (auto* v : {&r.u, &r.v, &r.zncc, &r.sigma_u, &r.sigma_v}) v->assign(total, 0.0);
  r.noise.assign(frames, 0.0);
  r.status.assign(total, PointStatus::kNotReached);
  r.reference_frame.assign(frames, 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (r.in_roi[k]) {
      r.status[k] = PointStatus::kOk;
      r.zncc[k] = 1.0;
    }
  }
}

// A run that matched nothing after the reference is an error, not fields of invalid points (a
// frame of none, as a shattered specimen's last ones, is not).
void RequireAMatch(const CorrelationOptions& co, const TrackResult& r) {
  if (std::any_of(r.status.begin() + static_cast<std::ptrdiff_t>(r.points()), r.status.end(),
                  [](PointStatus s) { return s == PointStatus::kOk; }))
    return;
  throw core::NumericalError(
      fmt::format("no point of the ROI was matched in any of the {} frames after the reference "
                  "(correlation.tolerance = {} px, "
                  "min_zncc = {}): set a tolerance IC-GN can reach (1e-4 px), a min_zncc the "
                  "images allow, or frames whose steps "
                  "the search covers",
                  r.frames - 1, co.tolerance, co.min_zncc),
      {1, std::nullopt, std::nullopt, "frame"});
}

}  // namespace

TrackResult Track(const DicConfig& config, const std::vector<Image>& raw_frames,
                  core::Progress& progress) {
  ROCKLAB_CHECK(raw_frames.size() >= 2, "Track needs a reference and one more frame");
  CheckGeometry(config, raw_frames[0]);
  TrackResult r;
  BuildGrid(config, raw_frames[0], r);
  AllocateResult(raw_frames.size(), r);
  Tracking tracking(config, raw_frames, r);
  progress.Start("dic", static_cast<std::uint64_t>(r.frames - 1));
  for (int f = 1; f < r.frames; ++f) {
    tracking.Frame(f);
    progress.Advance();
  }
  progress.Finish();
  RequireAMatch(config.correlation, r);
  StrainsAndGauges(config, r);
  return r;
}

}  // namespace rocklab::dic
