#include "dic/tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "core/error.hpp"
#include "dic/sequence.hpp"
#include "dic/speckle.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::dic {
namespace {

DicConfig Config(double cx, double cy, double radius) {
  DicConfig c;
  c.images.frame_rate = 1e5;
  c.roi.shape = RoiShape::kCircle;
  c.roi.center = {cx, cy};
  c.roi.radius = radius;
  c.correlation.subset_radius = 10;
  c.correlation.step = 8;
  c.strain.window = 3;
  return c;
}

// Issue 4: 5 % strain together with a 5 degree rotation, tracked over four frames with no
// failed point and no user seed (the tracker finds its own). The truth is the combined field,
// u(X) = R (I + E) (X - c) - (X - c).
TEST(Track, LargeStrainAndRotationWithoutUserSeed) {
  SpeckleOptions o;
  o.width = o.height = 200;
  const SpecklePattern pattern(o);
  std::vector<Image> frames = {pattern.Render(Translation(0, 0))};
  std::vector<DisplacementField> truths;
  for (int f = 1; f <= 4; ++f) {
    const double a = 5.0 * std::numbers::pi / 180.0 * f / 4.0, e = 0.05 * f / 4.0;
    const double c = std::cos(a), s = std::sin(a);
    DisplacementField truth = [=](double x, double y) {
      const double dx = (x - 100) * (1 + e), dy = (y - 100) * (1 - 0.3 * e);
      return std::array<double, 2>{c * dx - s * dy - (x - 100) + 0.7 * f,
                                   s * dx + c * dy - (y - 100) - 0.4 * f};
    };
    truths.push_back(truth);
    frames.push_back(pattern.Render(truth, static_cast<std::uint64_t>(f)));
  }
  const DicConfig config = Config(100, 100, 60);
  core::NullProgress progress;
  const TrackResult r = Track(config, frames, progress);
  const std::size_t n = r.points();
  int tracked = 0;
  double worst = 0.0;
  for (int f = 1; f <= 4; ++f) {
    for (std::size_t k = 0; k < n; ++k) {
      if (!r.in_roi[k]) continue;
      const std::size_t i = static_cast<std::size_t>(f) * n + k;
      ASSERT_EQ(r.status[i], PointStatus::kOk)
          << "frame " << f << " point " << r.x[k] << "," << r.y[k] << ": " << ToString(r.status[i]);
      const auto t = truths[static_cast<std::size_t>(f - 1)](r.x[k], r.y[k]);
      worst = std::max({worst, std::abs(r.u[i] - t[0]), std::abs(r.v[i] - t[1])});
      ++tracked;
    }
  }
  EXPECT_GT(tracked, 4 * 150);
  EXPECT_LT(worst, 0.02);  // px
}

TEST(Track, GaugesReadTheStrain) {
  SpeckleOptions o;
  o.width = o.height = 160;
  o.bit_depth = 16;
  o.full_scale = 4095;
  const SpecklePattern pattern(o);
  const auto truth = HomogeneousStrain(2e-3, -6e-4, 0.0, 80, 80);
  const std::vector<Image> frames = {pattern.Render(Translation(0, 0)), pattern.Render(truth, 1)};
  DicConfig config = Config(80, 80, 55);
  config.gauge = {{"line", GaugeKind::kLine, {{{40.0, 80.0}}, {{120.0, 80.0}}}},
                  {"area", GaugeKind::kArea, {{{50.0, 60.0}}, {{110.0, 100.0}}}}};
  core::NullProgress progress;
  const TrackResult r = Track(config, frames, progress);
  // The extensometer reads the engineering strain e = 2e-3; the area average the Green-Lagrange
  // strain e + e^2/2 of u along x.
  EXPECT_NEAR(r.gauges[0][1], 2e-3, 20e-6);
  EXPECT_NEAR(r.gauges[1][1], 2e-3 + 2e-6, 20e-6);
  EXPECT_DOUBLE_EQ(r.gauges[0][0], 0.0);
}

TEST(TrackBadInput, RoiOutsideImageSubsetLargerThanRoiUntextured) {
  SpeckleOptions o;
  o.width = o.height = 100;
  const SpecklePattern pattern(o);
  const std::vector<Image> frames = {pattern.Render(Translation(0, 0)),
                                     pattern.Render(Translation(0.5, 0), 1)};
  core::NullProgress progress;
  try {
    Track(Config(300, 300, 20), frames, progress);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the 100x100 px frames"), std::string::npos)
        << e.what();
  }
  try {
    Track(Config(50, 50, 8), frames, progress);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than the ROI"), std::string::npos) << e.what();
  }
  Image flat = frames[0];
  std::fill(flat.pixels.begin(), flat.pixels.end(), 128.0f);
  try {
    Track(Config(50, 50, 30), {flat, flat}, progress);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("untextured"), std::string::npos) << e.what();
  }
}

// Issue 21: an ROI that reaches past the frames, a gauge off the ROI, and a run in which no
// point converges are errors naming the cause (they ran with most points invalid, a NaN
// column, or an exit 0 with a crack reported).
TEST(TrackBadInput, RoiPastTheFramesGaugeOffTheRoiNothingConverged) {
  SpeckleOptions o;
  o.width = o.height = 100;
  const SpecklePattern pattern(o);
  const std::vector<Image> frames = {pattern.Render(Translation(0, 0)),
                                     pattern.Render(Translation(0.5, 0), 1)};
  core::NullProgress progress;
  const auto message = [&](const DicConfig& c) {
    try {
      Track(c, frames, progress);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message(Config(90, 50, 30)).find("reaches past the 100x100 px frames"),
            std::string::npos)
      << message(Config(90, 50, 30));
  DicConfig gauge = Config(50, 50, 30);
  gauge.gauge = {{"far", GaugeKind::kLine, {{{30.0, 50.0}}, {{95.0, 50.0}}}}};
  EXPECT_NE(message(gauge).find("gauge 'far': its point (95, 50) px lies outside the ROI"),
            std::string::npos)
      << message(gauge);
  DicConfig stuck = Config(50, 50, 30);
  stuck.correlation.tolerance = 1e-30;
  EXPECT_NE(message(stuck).find("no point of the ROI was matched in any of the 1 frames"),
            std::string::npos)
      << message(stuck);
}

TEST(Sequence, NaturalOrderWildcardsAndMismatchedFrames) {
  EXPECT_TRUE(NaturalLess("frame2.png", "frame10.png"));
  EXPECT_FALSE(NaturalLess("frame10.png", "frame2.png"));
  EXPECT_TRUE(NaturalLess("f007.tif", "f8.tif"));
  EXPECT_TRUE(WildcardMatch("*.png", "a.png"));
  EXPECT_FALSE(WildcardMatch("*.png", "a.tif"));
  EXPECT_TRUE(WildcardMatch("img_??.tif", "img_01.tif"));
  testing::TempDir dir;
  EXPECT_THROW(ListFrames(dir / "none", "*.png"), core::InputError);
  EXPECT_THROW(ListFrames(dir.path(), "*.png"), core::InputError);  // nothing matches
  SpeckleOptions o;
  o.width = o.height = 64;
  SaveImage(SpecklePattern(o).Render(Translation(0, 0)), dir / "f1.png");
  o.width = 80;
  SaveImage(SpecklePattern(o).Render(Translation(0, 0)), dir / "f2.png");
  const auto files = ListFrames(dir.path(), "f*.png");
  ASSERT_EQ(files.size(), 2u);
  try {
    LoadFrames(files);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("f2.png"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "f3.png") << "not a png";
  EXPECT_THROW(LoadImage(dir / "f3.png"), core::InputError);
}

// A 12-bit frame keeps its 4096 levels through a 16-bit PNG.
TEST(Image, TwelveBitFramesKeepTheirDepth) {
  testing::TempDir dir;
  SpeckleOptions o;
  o.width = o.height = 64;
  o.bit_depth = 16;
  o.full_scale = 4095;
  const Image a = SpecklePattern(o).Render(Translation(0, 0));
  SaveImage(a, dir / "a.png");
  const Image b = LoadImage(dir / "a.png");
  EXPECT_EQ(b.bit_depth, 16);
  EXPECT_EQ(b.pixels, a.pixels);
  EXPECT_GT(*std::max_element(b.pixels.begin(), b.pixels.end()), 255.0f);
}

}  // namespace
}  // namespace rocklab::dic

namespace rocklab::dic {
namespace {

// Issue 4: reference update over 100 frames with drift under 0.05 px. A rigid motion of 0.37 px
// per frame (37 px in all, far beyond any one subset's reach from frame 0) tracked with the
// previous frame as reference; the accumulated displacement is compared with the truth at the
// last frame.
TEST(Track, IncrementalReferenceOver100FramesDriftsLessThanFiveHundredthsOfAPixel) {
  SpeckleOptions o;
  o.width = 200;
  o.height = 120;
  o.bit_depth = 16;
  o.full_scale = 4095;
  o.supersample = 2;
  const SpecklePattern pattern(o);
  std::vector<Image> frames;
  for (int f = 0; f <= 100; ++f)
    frames.push_back(
        pattern.Render(Translation(0.37 * f, 0.11 * f), static_cast<std::uint64_t>(f)));
  DicConfig c = Config(50, 50, 20);
  c.roi.shape = RoiShape::kRectangle;
  c.roi.corner = {30, 30};
  c.roi.size = {40, 40};
  c.correlation.step = 10;
  c.correlation.reference = ReferencePolicy::kIncremental;
  c.correlation.interpolation =
      Interpolation::kBSpline5;  // the cubic's 0.0004-0.0006 px a step add up to 0.04-0.06
  c.correlation.prefilter_sigma = 0.0;
  core::NullProgress progress;
  const TrackResult r = Track(c, frames, progress);
  const std::size_t n = r.points();
  double worst = 0;
  int tracked = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!r.in_roi[k]) continue;
    const std::size_t i = 100 * n + k;
    ASSERT_EQ(r.status[i], PointStatus::kOk) << ToString(r.status[i]);
    worst = std::max({worst, std::abs(r.u[i] - 37.0), std::abs(r.v[i] - 11.0)});
    ++tracked;
  }
  EXPECT_GE(tracked, 20);
  EXPECT_LT(worst, 0.05);
}

}  // namespace
}  // namespace rocklab::dic

namespace rocklab::dic {
namespace {

// The cheaper interpolations through the whole tracker: worst mean bias over shifts 0..1 px
// measured 0.0085 px (Keys bicubic) and 0.024 px (bilinear) on 8-bit frames, against 0.001 for
// the cubic B-spline; here one 0.3 px shift, where both are near their worst.
TEST(Track, BicubicAndBilinearInterpolationTrackWithTheirLargerBias) {
  SpeckleOptions o;
  o.width = o.height = 120;
  const SpecklePattern pattern(o);
  const std::vector<Image> frames = {pattern.Render(Translation(0, 0)),
                                     pattern.Render(Translation(0.3, 0.3), 1)};
  core::NullProgress progress;
  for (auto [kind, tol] :
       {std::pair{Interpolation::kBicubic, 0.015}, std::pair{Interpolation::kBilinear, 0.04}}) {
    DicConfig c = Config(60, 60, 30);
    c.correlation.interpolation = kind;
    const TrackResult r = Track(c, frames, progress);
    double mean = 0;
    int n = 0;
    for (std::size_t k = 0; k < r.points(); ++k) {
      const std::size_t i = r.points() + k;
      if (!r.in_roi[k] || r.status[i] != PointStatus::kOk) continue;
      mean += r.u[i] - 0.3;
      ++n;
    }
    ASSERT_GT(n, 20);
    EXPECT_LT(std::abs(mean / n), tol) << core::EnumToString(kind);
  }
}

}  // namespace
}  // namespace rocklab::dic

namespace rocklab::dic {
namespace {

// correlation.threads (rocklab dic track --threads) changes how the points are shared out, not
// what they give: one thread and two give the same fields to the bit.
TEST(Track, ThreadsDoNotChangeTheResult) {
  SpeckleOptions o;
  o.width = o.height = 160;
  const SpecklePattern pattern(o);
  const std::vector<Image> frames = {
      pattern.Render(Translation(0, 0)),
      pattern.Render(HomogeneousStrain(0.01, -0.003, 0.002, 80, 80), 1)};
  core::NullProgress progress;
  DicConfig one = Config(80, 80, 55), two = one;
  one.correlation.threads = 1;
  two.correlation.threads = 2;
  const TrackResult a = Track(one, frames, progress), b = Track(two, frames, progress);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.sigma_u, b.sigma_u);
}

}  // namespace
}  // namespace rocklab::dic

namespace rocklab::dic {
namespace {

// A step beyond the seed's integer search (60 px against its 40): the block's phase correlation
// guesses it, independently of any earlier warp, and every point is tracked to the truth.
TEST(Track, AStepBeyondTheSearchIsGuessedByPhaseCorrelation) {
  SpeckleOptions o;
  o.width = o.height = 256;
  const SpecklePattern pattern(o);
  const std::vector<Image> frames = {pattern.Render(Translation(0, 0)),
                                     pattern.Render(Translation(60.3, -25.6), 1)};
  DicConfig c;
  c.images.frame_rate = 1e5;
  c.roi.shape = RoiShape::kRectangle;
  c.roi.corner = {20, 60};
  c.roi.size = {130, 140};
  c.correlation.subset_radius = 10;
  c.correlation.step = 10;
  core::NullProgress progress;
  const TrackResult r = Track(c, frames, progress);
  const std::size_t n = r.points();
  int tracked = 0;
  double worst = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!r.in_roi[k]) continue;
    ASSERT_EQ(r.status[n + k], PointStatus::kOk)
        << r.x[k] << "," << r.y[k] << ": " << ToString(r.status[n + k]);
    worst = std::max({worst, std::abs(r.u[n + k] - 60.3), std::abs(r.v[n + k] + 25.6)});
    ++tracked;
  }
  EXPECT_GT(tracked, 150);
  EXPECT_LT(worst, 0.02);
}

}  // namespace
}  // namespace rocklab::dic
