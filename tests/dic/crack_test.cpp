#include "dic/crack.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dic/speckle.hpp"
#include "dic/tracker.hpp"

namespace rocklab::dic {
namespace {

// A 12-bit camera's 256 px frames with grey-level noise 2 (as the disc sequences).
SpecklePattern Pattern(std::uint64_t seed = 1) {
  SpeckleOptions o;
  o.width = o.height = 256;
  o.bit_depth = 16;
  o.full_scale = 4095;
  o.noise = 2.0;
  o.supersample = 3;
  o.seed = seed;
  return SpecklePattern(o);
}

DicConfig Square(int subset_radius) {
  DicConfig c;
  c.images.frame_rate = 1e5;
  c.roi.shape = RoiShape::kRectangle;
  c.roi.corner = {28, 28};
  c.roi.size = {200, 200};
  c.correlation.subset_radius = subset_radius;
  c.correlation.step = 5;
  return c;
}

// The frames of `fields` (frame 0 undeformed) tracked and searched for a crack.
CrackResult CrackOf(const std::vector<DisplacementField>& fields, const DicConfig& config,
                    std::size_t* flagged = nullptr) {
  const SpecklePattern pattern = Pattern();
  std::vector<Image> frames = {pattern.Render(Translation(0, 0))};
  for (std::size_t f = 0; f < fields.size(); ++f)
    frames.push_back(pattern.Render(fields[f], f + 1));
  core::NullProgress progress;
  const TrackResult r = Track(config, frames, progress);
  const CrackResult c = DetectCrack(r, config.crack);
  if (flagged)
    *flagged = static_cast<std::size_t>(std::count(c.flagged.begin(), c.flagged.end(), 1));
  return c;
}

// Issue 21: smooth fields are not cracks. Sinusoids of 0.5 px amplitude (the DIC Challenge
// star's) with periods from 10 px (below what a 21 px subset resolves) to 200 px.
TEST(CrackDetector, SilentOnSinusoids) {
  for (double period : {10.0, 20.0, 30.0, 50.0, 100.0, 200.0}) {
    std::size_t flagged = 0;
    const CrackResult c = CrackOf({Sinusoid(0.5, period)}, Square(10), &flagged);
    EXPECT_FALSE(c.onset_frame.has_value())
        << "period " << period << " px: " << flagged << " points flagged, longest " << c.longest[1];
  }
}

TEST(CrackDetector, SilentOnRotationsTranslationsAndSmallSubsets) {
  std::size_t flagged = 0;
  const double deg = std::numbers::pi / 180;
  CrackResult c = CrackOf({Rotation(15 * deg, 128, 128)}, Square(10), &flagged);
  EXPECT_FALSE(c.onset_frame.has_value())
      << "15 degrees: " << flagged << " flagged, longest " << c.longest[1];
  c = CrackOf({Translation(3.3, -1.7)}, Square(3), &flagged);
  EXPECT_FALSE(c.onset_frame.has_value())
      << "translation, r = 3: " << flagged << " flagged, longest " << c.longest[1];
  c = CrackOf({Sinusoid(0.5, 60.0)}, Square(3), &flagged);
  EXPECT_FALSE(c.onset_frame.has_value())
      << "sinusoid, r = 3: " << flagged << " flagged, longest " << c.longest[1];
  std::vector<DisplacementField> stepped;
  for (int f = 1; f <= 3; ++f) {
    const double a = 5 * deg * f / 3.0, e = 0.05 * f / 3.0, co = std::cos(a), si = std::sin(a);
    stepped.push_back([=](double x, double y) {
      const double dx = (x - 128) * (1 + e), dy = (y - 128) * (1 - 0.3 * e);
      return std::array<double, 2>{co * dx - si * dy - (x - 128), si * dx + co * dy - (y - 128)};
    });
  }
  c = CrackOf(stepped, Square(10), &flagged);
  EXPECT_FALSE(c.onset_frame.has_value())
      << "5 % + 5 degrees in three steps: " << flagged << " flagged";
}

}  // namespace
}  // namespace rocklab::dic
namespace rocklab::dic {
namespace {
// Issue 21: every point called valid is right. 5 % strain with 5 degrees reached in three frames
// on 512 px frames (7,921 points), and a 15 degree rotation in one: no valid point more than
// 0.1 px off the truth (they were off by up to 51 and 68 px) and none lost inside the image (309
// were in the stepped sequence; the rotation loses only corners whose subsets leave the frame).
double WorstValid(const std::vector<DisplacementField>& fields, int size, int* lost) {
  SpeckleOptions o;
  o.width = o.height = size;
  const SpecklePattern pattern(o);
  std::vector<Image> frames = {pattern.Render(Translation(0, 0))};
  for (std::size_t f = 0; f < fields.size(); ++f)
    frames.push_back(pattern.Render(fields[f], f + 1));
  DicConfig c;
  c.images.frame_rate = 1e5;
  c.roi.shape = RoiShape::kRectangle;
  c.roi.corner = {36, 36};
  c.roi.size = {size - 72.0, size - 72.0};
  c.correlation.subset_radius = 10;
  c.correlation.step = 5;
  core::NullProgress progress;
  const TrackResult r = Track(c, frames, progress);
  const std::size_t n = r.points();
  double worst = 0.0;
  *lost = 0;
  for (std::size_t f = 1; f <= fields.size(); ++f) {
    for (std::size_t k = 0; k < n; ++k) {
      if (!r.in_roi[k]) continue;
      const PointStatus s = r.status[f * n + k];
      const auto t = fields[f - 1](r.x[k], r.y[k]);
      if (s != PointStatus::kOk) {
        // Lost inside the image: its deformed subset and the interpolation's 4 px border within the
        // frame.
        const double x = r.x[k] + t[0], y = r.y[k] + t[1], m = c.correlation.subset_radius + 4.0;
        *lost += x >= m && y >= m && x <= size - 1 - m && y <= size - 1 - m;
        continue;
      }
      worst = std::max({worst, std::abs(r.u[f * n + k] - t[0]), std::abs(r.v[f * n + k] - t[1])});
    }
  }
  return worst;
}

TEST(Validity, SteppedStrainAndRotationHaveNoWrongValidPoint) {
  const double deg = std::numbers::pi / 180;
  std::vector<DisplacementField> stepped;
  for (int f = 1; f <= 3; ++f) {
    const double a = 5 * deg * f / 3.0, e = 0.05 * f / 3.0, co = std::cos(a), si = std::sin(a);
    stepped.push_back([=](double x, double y) {
      const double dx = (x - 256) * (1 + e), dy = (y - 256) * (1 - 0.3 * e);
      return std::array<double, 2>{co * dx - si * dy - (x - 256), si * dx + co * dy - (y - 256)};
    });
  }
  int lost = 0;
  EXPECT_LT(WorstValid(stepped, 512, &lost), 0.1);
  EXPECT_EQ(lost, 0);
  EXPECT_LT(WorstValid({Rotation(15 * deg, 256, 256)}, 512, &lost), 0.1);
  EXPECT_EQ(lost, 0);
}
}  // namespace
}  // namespace rocklab::dic
namespace rocklab::dic {
namespace {
// Issue 21: the per-point uncertainty sqrt(2 sigma^2 (H^-1)_uu), with sigma estimated from the
// matches' residuals, against the scatter it predicts: a 12-bit pattern translated by
// (0.3, -0.2) px (the interpolation bias there is under 1e-3 px) with grey-level noise 2 and 5;
// the RMS of sigma_u and sigma_v over the points within 20 % of the RMS error of u and v about
// the truth (measured 0.99 and 1.03), and the estimated noise within 10 % of the generator's
// (2.03 and 4.77).
TEST(Uncertainty, PredictsTheScatterAtNoiseTwoAndFive) {
  for (double noise : {2.0, 5.0}) {
    SpeckleOptions o;
    o.width = o.height = 256;
    o.bit_depth = 16;
    o.full_scale = 4095;
    o.noise = noise;
    o.supersample = 3;
    const SpecklePattern pattern(o);
    const std::vector<Image> frames = {pattern.Render(Translation(0, 0)),
                                       pattern.Render(Translation(0.3, -0.2), 1)};
    DicConfig c;
    c.images.frame_rate = 1e5;
    c.roi.shape = RoiShape::kRectangle;
    c.roi.corner = {28, 28};
    c.roi.size = {200, 200};
    c.correlation.subset_radius = 10;
    c.correlation.step = 5;
    core::NullProgress progress;
    const TrackResult r = Track(c, frames, progress);
    const std::size_t n = r.points();
    double err2 = 0.0, sig2 = 0.0;
    int count = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (!r.in_roi[k] || r.status[n + k] != PointStatus::kOk) continue;
      err2 += (r.u[n + k] - 0.3) * (r.u[n + k] - 0.3) + (r.v[n + k] + 0.2) * (r.v[n + k] + 0.2);
      sig2 += r.sigma_u[n + k] * r.sigma_u[n + k] + r.sigma_v[n + k] * r.sigma_v[n + k];
      ++count;
    }
    ASSERT_GT(count, 1000);
    const double measured = std::sqrt(err2 / count), predicted = std::sqrt(sig2 / count);
    EXPECT_NEAR(predicted / measured, 1.0, 0.2)
        << "noise " << noise << ": predicted " << predicted << " px, measured " << measured;
    EXPECT_NEAR(r.noise[1] / noise, 1.0, 0.1) << "noise " << noise << ": estimated " << r.noise[1];
  }
}
}  // namespace
}  // namespace rocklab::dic
