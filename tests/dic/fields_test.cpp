// Tracking the fields of the founding tests: the Brazilian disc, its crack, fields with
// curvature (second-order shape function) and a decorrelating sequence (reference update).
#include <gtest/gtest.h>

#include <cmath>

#include "dic/crack.hpp"
#include "dic/speckle.hpp"
#include "dic/tracker.hpp"

namespace rocklab::dic {
namespace {

SpeckleOptions TwelveBitCamera(int size) {
  SpeckleOptions o;
  o.width = o.height = size;
  o.bit_depth = 16;
  o.full_scale = 4095;
  o.noise = 2.0;
  o.supersample = 3;
  return o;
}

DicConfig DiscConfig(double cx, double cy, double radius) {
  DicConfig c;
  c.images.frame_rate = 1e5;
  c.roi.shape = RoiShape::kCircle;
  c.roi.center = {cx, cy};
  c.roi.radius = radius;
  c.correlation.subset_radius = 10;
  c.correlation.step = 5;
  return c;
}

// Worst |measured - true| displacement over the valid points of frame f.
double WorstError(const TrackResult& r, int f, const DisplacementField& truth,
                  int* valid = nullptr) {
  const std::size_t n = r.points();
  double worst = 0;
  int count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = static_cast<std::size_t>(f) * n + k;
    if (!r.in_roi[k] || r.status[i] != PointStatus::kOk) continue;
    const auto t = truth(r.x[k], r.y[k]);
    worst = std::max({worst, std::abs(r.u[i] - t[0]), std::abs(r.v[i] - t[1])});
    ++count;
  }
  if (valid) *valid = count;
  return worst;
}

// Issue 4: the Brazilian disc field within 0.02 px. The analytic plane-stress field of a disc of
// radius 110 px at sigma_t / E = 1.5e-3, 12-bit frames with 2 grey levels of noise; every ROI
// point tracked. Near the loads the field curves too fast for an affine subset (measured worst
// 0.036 px at 0.85 R, 17 px from a load; 0.016 px at 0.8 R); the quadratic shape function
// holds 0.013 px out to 0.85 R.
TEST(Fields, BrazilianDiscFieldWithinTwoHundredthsOfAPixel) {
  const SpecklePattern pattern(TwelveBitCamera(256));
  const DisplacementField truth = BrazilianDisc(128, 128, 110, 1.5e-3, 0.25);
  const std::vector<Image> frames = {pattern.Render(Translation(0, 0)), pattern.Render(truth, 1)};
  core::NullProgress progress;
  for (const auto& [order, roi] : {std::pair{1, 0.8}, std::pair{2, 0.85}}) {
    DicConfig c = DiscConfig(128, 128, roi * 110);
    c.correlation.shape_function =
        order == 2 ? rocklab::dic::ShapeFunction::kQuadratic : rocklab::dic::ShapeFunction::kAffine;
    const TrackResult r = Track(c, frames, progress);
    int valid = 0;
    const double worst = WorstError(r, 1, truth, &valid);
    EXPECT_EQ(valid, std::count(r.in_roi.begin(), r.in_roi.end(), 1)) << "order " << order;
    EXPECT_LT(worst, 0.02) << "order " << order;
  }
}

// The second-order shape function follows curvature that the affine one averages away: the
// quadratic field u = kappa (x - c)^2 / 2, v = kappa (y - c)^2 / 2 with kappa = 1e-3 / px. An
// affine subset fits the parabola over its (2r+1) pixels, so its centre value carries the mean
// of kappa dx^2 / 2 over dx = -r..r, kappa r (r + 1) / 6 = 0.0183 px at r = 10; the quadratic
// shape function represents the field exactly. No prefilter: blurring frames whose strain
// varies this much (6.5 % at the ROI's edge, 1 % across a subset) is not the same as warping
// the blurred reference (measured worst 0.027 px with the 0.8 px prefilter).
TEST(Fields, SecondOrderShapeFunctionFollowsCurvature) {
  SpeckleOptions o = TwelveBitCamera(200);
  o.noise = 0;
  const SpecklePattern pattern(o);
  const double kappa = 1e-3;
  const DisplacementField truth = [kappa](double x, double y) {
    return std::array<double, 2>{0.5 * kappa * (x - 100) * (x - 100),
                                 0.5 * kappa * (y - 100) * (y - 100)};
  };
  const std::vector<Image> frames = {pattern.Render(Translation(0, 0)), pattern.Render(truth, 1)};
  core::NullProgress progress;
  for (const int order : {1, 2}) {
    DicConfig c = DiscConfig(100, 100, 70);
    c.correlation.shape_function =
        order == 2 ? rocklab::dic::ShapeFunction::kQuadratic : rocklab::dic::ShapeFunction::kAffine;
    c.correlation.prefilter_sigma = 0.0;
    const TrackResult r = Track(c, frames, progress);
    const std::size_t n = r.points();
    double mean = 0, worst = 0;
    int valid = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (!r.in_roi[k] || r.status[n + k] != PointStatus::kOk) continue;
      const auto t = truth(r.x[k], r.y[k]);
      mean += 0.5 * ((r.u[n + k] - t[0]) + (r.v[n + k] - t[1]));
      worst = std::max({worst, std::abs(r.u[n + k] - t[0]), std::abs(r.v[n + k] - t[1])});
      ++valid;
    }
    EXPECT_EQ(valid, std::count(r.in_roi.begin(), r.in_roi.end(), 1));
    mean /= valid;
    if (order == 1) {
      EXPECT_NEAR(mean, kappa * 10 * 11 / 6.0, 0.003);
    } else {
      EXPECT_LT(worst,
                0.005);  // 12-bit quantisation and interpolation: a fifth of the affine error
    }
  }
}

// Issue 4: subsets that straddle a crack flagged (at least 90 % of them) and the onset within
// one frame of the truth. A disc loaded over 9 frames splits along its loaded diameter at
// frame 6 (opening 0.5 px there, 2 px at the last frame). A subset straddles the crack when
// its (2r+1)-px square holds the crack line: |x - x_crack| <= r.
TEST(Fields, CrackFlaggedAndOnsetWithinOneFrame) {
  const SpecklePattern pattern(TwelveBitCamera(256));
  const int frames_count = 9, onset = 6;
  std::vector<Image> frames;
  CrackOpening crack;
  crack.x = 128.0;
  crack.y0 = 0;
  crack.y1 = 256;
  for (int f = 0; f < frames_count; ++f) {
    crack.opening = f < onset ? 0.0 : 0.5 + 1.5 * (f - onset) / (frames_count - 1 - onset);
    frames.push_back(
        pattern.Render(BrazilianDisc(128, 128, 110, 1.5e-3 * f / (frames_count - 1), 0.25),
                       static_cast<std::uint64_t>(f), &crack));
  }
  const DicConfig c = DiscConfig(128, 128, 0.85 * 110);
  core::NullProgress progress;
  const TrackResult r = Track(c, frames, progress);
  const CrackResult cr = DetectCrack(r, c.crack);
  ASSERT_TRUE(cr.onset_frame.has_value());
  EXPECT_LE(std::abs(*cr.onset_frame - onset), 1);
  const std::size_t n = r.points();
  for (int f = onset; f < frames_count; ++f) {
    int straddling = 0, flagged = 0, false_flags = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (!r.in_roi[k]) continue;
      const bool straddles = std::abs(r.x[k] - crack.x) <= c.correlation.subset_radius;
      const bool flag = cr.flagged[static_cast<std::size_t>(f) * n + k] != 0;
      straddling += straddles;
      flagged += straddles && flag;
      false_flags += !straddles && flag;
    }
    ASSERT_GT(straddling, 100);
    EXPECT_GE(flagged, 0.9 * straddling) << "frame " << f;
    // Beyond the straddling band only the first neighbours of it may carry a jump.
    EXPECT_LT(false_flags, straddling) << "frame " << f;
  }
  // No crack, no flags: the same loading without the crack.
  std::vector<Image> intact;
  for (int f = 0; f < frames_count; ++f) {
    intact.push_back(
        pattern.Render(BrazilianDisc(128, 128, 110, 1.5e-3 * f / (frames_count - 1), 0.25),
                       static_cast<std::uint64_t>(f)));
  }
  const CrackResult none = DetectCrack(Track(c, intact, progress), c.crack);
  EXPECT_FALSE(none.onset_frame.has_value());
}

// The auto reference: a speckle pattern that changes over the sequence (a second pattern fades
// in while the specimen translates) loses correlation with frame 0, so a fixed reference loses
// the points; `auto` moves the reference whenever the median ZNCC falls below update_zncc and
// keeps most points. The fading-in pattern is structured noise that moves with the specimen:
// each match against a reference that holds a different mix errs (the ROI mean by 0.04 px at
// a 25 % mix, single points by several tenths) and the errors of the updates add up (ROI mean
// 0.17 px at the end, measured); a 0.3 px bound on the mean still catches lost bookkeeping
// (4 px of displacement). AutoReferenceAccumulatesLikeIncremental checks the sums exactly.
TEST(Fields, AutoReferenceFollowsADecorrelatingPattern) {
  SpeckleOptions o = TwelveBitCamera(120);
  o.noise = 0;
  const SpecklePattern first(o);
  o.seed = 99;
  const SpecklePattern second(o);
  std::vector<Image> frames;
  const int count = 21;
  for (int f = 0; f < count; ++f) {
    const float a = static_cast<float>(f) / (count - 1);
    const DisplacementField move = Translation(0.2 * f, -0.1 * f);
    Image i = first.Render(move, 0);
    const Image j = second.Render(move, 0);
    for (std::size_t p = 0; p < i.pixels.size(); ++p)
      i.pixels[p] = std::round((1 - a) * i.pixels[p] + a * j.pixels[p]);
    frames.push_back(std::move(i));
  }
  DicConfig c = DiscConfig(60, 60, 30);
  c.correlation.step = 6;
  core::NullProgress progress;
  const auto roi_points = [](const TrackResult& r) {
    return std::count(r.in_roi.begin(), r.in_roi.end(), 1);
  };
  c.correlation.reference = ReferencePolicy::kFixed;
  const TrackResult fixed = Track(c, frames, progress);
  int fixed_valid = 0;
  WorstError(fixed, count - 1, Translation(4.0, -2.0), &fixed_valid);
  EXPECT_LT(fixed_valid, roi_points(fixed) / 10);  // the last frame shares little with frame 0
  c.correlation.reference = ReferencePolicy::kAuto;
  const TrackResult automatic = Track(c, frames, progress);
  const std::size_t n = automatic.points(), last = static_cast<std::size_t>(count - 1) * n;
  double mean_u = 0, mean_v = 0;
  int valid = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!automatic.in_roi[k] || automatic.status[last + k] != PointStatus::kOk) continue;
    mean_u += automatic.u[last + k];
    mean_v += automatic.v[last + k];
    ++valid;
  }
  // The points the structured noise throws several tenths off their neighbours fail the
  // normalised median test and are not called valid (8 of 81 here, each then lost when the
  // reference moves); the rest stay.
  EXPECT_GE(valid, 0.85 * static_cast<double>(roi_points(automatic)));
  EXPECT_NEAR(mean_u / valid, 4.0, 0.3);
  EXPECT_NEAR(mean_v / valid, -2.0, 0.3);
  // Each move of the reference follows a frame whose median ZNCC fell below update_zncc.
  int updates = 0;
  for (int f = 2; f < count; ++f) {
    const int was = automatic.reference_frame[static_cast<std::size_t>(f - 1)];
    const int now = automatic.reference_frame[static_cast<std::size_t>(f)];
    if (now == was) continue;
    ++updates;
    EXPECT_EQ(now, f - 1);
    std::vector<double> z;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = static_cast<std::size_t>(f - 1) * n + k;
      if (automatic.status[i] == PointStatus::kOk) z.push_back(automatic.zncc[i]);
    }
    std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
    EXPECT_LT(z[z.size() / 2], c.correlation.update_zncc) << "frame " << f - 1;
  }
  EXPECT_GT(updates, 0);
  EXPECT_LT(updates, count - 2);  // not every frame, as `incremental` would
}

// The same bookkeeping without the structured noise: a clean translation of 0.4 px a frame. At
// the default threshold `auto` never moves the reference; at update_zncc = 0.9999999 it moves it
// every frame and must then agree with `incremental`, and both with the truth (the prefiltered
// 12-bit frames match with 1 - ZNCC of about 1.5e-6).
TEST(Fields, AutoReferenceAccumulatesLikeIncremental) {
  const SpecklePattern pattern(TwelveBitCamera(120));
  std::vector<Image> frames;
  const int count = 31;
  for (int f = 0; f < count; ++f)
    frames.push_back(pattern.Render(Translation(0.4 * f, 0.15 * f), static_cast<std::uint64_t>(f)));
  DicConfig c = DiscConfig(45, 50, 20);
  c.correlation.step = 8;
  core::NullProgress progress;
  c.correlation.reference = ReferencePolicy::kAuto;
  const TrackResult quiet = Track(c, frames, progress);
  EXPECT_EQ(quiet.reference_frame.back(), 0);
  c.correlation.update_zncc = 0.9999999;
  const TrackResult every = Track(c, frames, progress);
  EXPECT_EQ(every.reference_frame.back(), count - 2);
  c.correlation.reference = ReferencePolicy::kIncremental;
  const TrackResult incremental = Track(c, frames, progress);
  const DisplacementField truth = Translation(0.4 * (count - 1), 0.15 * (count - 1));
  EXPECT_LT(WorstError(every, count - 1, truth), 0.05);
  EXPECT_LT(WorstError(quiet, count - 1, truth), 0.01);
  const std::size_t last = static_cast<std::size_t>(count - 1) * every.points();
  for (std::size_t k = 0; k < every.points(); ++k) {
    if (!every.in_roi[k]) continue;
    ASSERT_EQ(every.status[last + k], PointStatus::kOk);
    EXPECT_NEAR(every.u[last + k], incremental.u[last + k], 2e-3);
    EXPECT_NEAR(every.v[last + k], incremental.v[last + k], 2e-3);
  }
}

}  // namespace
}  // namespace rocklab::dic
