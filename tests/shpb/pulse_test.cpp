#include "shpb/pulse.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.hpp"

namespace rocklab::shpb {
namespace {

// A linear-ramp trapezoid from sample 1000 (ramp 50 samples) to 3000, with white noise.
std::vector<double> Trapezoid(double noise, std::uint64_t seed) {
  core::Rng rng(seed);
  std::vector<double> s(6000);
  for (std::size_t k = 0; k < s.size(); ++k) {
    double v = 0;
    if (k >= 1000 && k < 1050) v = (static_cast<double>(k) - 1000) / 50.0;
    if (k >= 1050 && k < 2950) v = 1.0;
    if (k >= 2950 && k < 3000) v = (3000 - static_cast<double>(k)) / 50.0;
    s[k] = 1e-3 * v + noise * rng.Normal();
  }
  return s;
}

TEST(Baseline, MeanAndStandardDeviation) {
  const std::vector<double> s = {1, 3, 1, 3, 100};
  const Baseline b = MeasureBaseline(s, 4);
  EXPECT_DOUBLE_EQ(b.level, 2.0);
  EXPECT_NEAR(b.noise, std::sqrt(4.0 / 3.0), 1e-12);  // sample standard deviation
}

// The onset of a linear ramp extrapolates exactly to where it leaves zero.
TEST(DetectPulse, FindsStartEndAndOnsetOfANoisyTrapezoid) {
  const auto s = Trapezoid(1e-5, 4);
  std::string reason;
  const auto p = DetectPulse(s, 0, s.size(), 1e-5, {}, reason);
  ASSERT_TRUE(p.has_value()) << reason;
  EXPECT_NEAR(p->onset, 1000.0, 1.5);
  EXPECT_GE(p->begin, 995u);
  EXPECT_LE(p->begin, 1002u);
  EXPECT_GE(p->end, 2995u);
  EXPECT_LE(p->end, 3002u);
  EXPECT_NEAR(p->peak, 1e-3, 5e-5);
}

TEST(DetectPulse, NoiseAloneIsNoPulseAndSaysWhy) {
  const auto s = Trapezoid(1e-5, 5);
  std::vector<double> noise_only(s.begin(), s.begin() + 900);
  std::string reason;
  EXPECT_FALSE(DetectPulse(noise_only, 0, noise_only.size(), 1e-5, {}, reason).has_value());
  EXPECT_NE(reason.find("times the noise level"), std::string::npos) << reason;
}

TEST(DetectOnset, IgnoresALoneSpike) {
  auto s = Trapezoid(1e-5, 6);
  s[500] = 0.8e-3;  // one spike well before the pulse
  const auto onset = DetectOnset(s, 0, 4000, 1e-5, {});
  ASSERT_TRUE(onset.has_value());
  EXPECT_NEAR(*onset, 1000.0, 1.5);
}

TEST(LongestRunAt, CountsConsecutiveSamplesAtALevel) {
  const std::vector<double> raw = {1, 2, 2, 2, 1, 2, 2};
  EXPECT_EQ(LongestRunAt(raw, 0, raw.size(), 2.0), 3u);
  EXPECT_EQ(LongestRunAt(raw, 4, raw.size(), 2.0), 2u);
}

}  // namespace
}  // namespace rocklab::shpb
