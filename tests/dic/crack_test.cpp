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
  c.roi.center = {128, 128};
  c.roi.size = {200, 200};
  c.correlation.subset_radius = subset_radius;
  c.correlation.step = 5;
  return c;
}

// The frames of `fields` (frame 0 undeformed) tracked and searched for a crack.
CrackResult CrackOf(const std::vector<DisplacementField>& fields, const DicConfig& config, std::size_t* flagged = nullptr) {
  const SpecklePattern pattern = Pattern();
  std::vector<Image> frames = {pattern.Render(Translation(0, 0))};
  for (std::size_t f = 0; f < fields.size(); ++f) frames.push_back(pattern.Render(fields[f], f + 1));
  core::NullProgress progress;
  const TrackResult r = Track(config, frames, progress);
  const CrackResult c = DetectCrack(r, config.crack);
  if (flagged) *flagged = static_cast<std::size_t>(std::count(c.flagged.begin(), c.flagged.end(), 1));
  return c;
}

// Issue 21: smooth fields are not cracks. Sinusoids of 0.5 px amplitude (the DIC Challenge
// star's) with periods from 10 px (below what a 21 px subset resolves) to 200 px.
TEST(CrackDetector, SilentOnSinusoids) {
  for (double period : {10.0, 20.0, 30.0, 50.0, 100.0, 200.0}) {
    std::size_t flagged = 0;
    const CrackResult c = CrackOf({Sinusoid(0.5, period)}, Square(10), &flagged);
    EXPECT_FALSE(c.onset_frame.has_value()) << "period " << period << " px: " << flagged << " points flagged, longest " << c.longest[1];
  }
}

TEST(CrackDetector, SilentOnRotationsTranslationsAndSmallSubsets) {
  std::size_t flagged = 0;
  const double deg = std::numbers::pi / 180;
  CrackResult c = CrackOf({Rotation(15 * deg, 128, 128)}, Square(10), &flagged);
  EXPECT_FALSE(c.onset_frame.has_value()) << "15 degrees: " << flagged << " flagged, longest " << c.longest[1];
  c = CrackOf({Translation(3.3, -1.7)}, Square(3), &flagged);
  EXPECT_FALSE(c.onset_frame.has_value()) << "translation, r = 3: " << flagged << " flagged, longest " << c.longest[1];
  c = CrackOf({Sinusoid(0.5, 60.0)}, Square(3), &flagged);
  EXPECT_FALSE(c.onset_frame.has_value()) << "sinusoid, r = 3: " << flagged << " flagged, longest " << c.longest[1];
  std::vector<DisplacementField> stepped;
  for (int f = 1; f <= 3; ++f) {
    const double a = 5 * deg * f / 3.0, e = 0.05 * f / 3.0, co = std::cos(a), si = std::sin(a);
    stepped.push_back([=](double x, double y) {
      const double dx = (x - 128) * (1 + e), dy = (y - 128) * (1 - 0.3 * e);
      return std::array<double, 2>{co * dx - si * dy - (x - 128), si * dx + co * dy - (y - 128)};
    });
  }
  c = CrackOf(stepped, Square(10), &flagged);
  EXPECT_FALSE(c.onset_frame.has_value()) << "5 % + 5 degrees in three steps: " << flagged << " flagged";
}

}  // namespace
}  // namespace rocklab::dic
