// Study statistics: the Weibull fit, crack starts and crack tortuosity (issue 6).
#include "dem/study.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace rocklab::dem {
namespace {

std::vector<double> Draw(double scale, double shape, int n, std::uint64_t seed) {
  core::Rng rng(seed);
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(rng.Weibull(scale, shape));
  return x;
}

// 200 strengths from m = 8, eta0 = 10 MPa: the MLE's standard errors are about 0.78 m / sqrt(n)
// for m (0.44) and 1.05 eta0 / (m sqrt(n)) for eta0 (0.9 %) (the inverse Fisher information of
// the Weibull law); the fit lands within 3 of them and its interval holds the true m.
TEST(WeibullFit, RecoversAKnownModulus) {
  const WeibullFit f = FitWeibull(Draw(10e6, 8, 200, 17));
  EXPECT_EQ(f.samples, 200u);
  EXPECT_NEAR(f.modulus, 8.0, 3 * 0.44);
  EXPECT_NEAR(f.scale / 10e6, 1.0, 3 * 0.0093);
  EXPECT_LT(f.modulus_low, 8.0);
  EXPECT_GT(f.modulus_high, 8.0);
  EXPECT_LT(f.modulus_low, f.modulus);
  EXPECT_GT(f.modulus_high, f.modulus);
}

// Ceres' optimum is the maximum of the profile likelihood found independently (golden section
// over ln m), and the interval's ends are where the profile fell by 3.84 / 2.
TEST(WeibullFit, CeresOptimumIsTheProfileMaximum) {
  const std::vector<double> x = Draw(3.0, 2.5, 40, 5);
  const WeibullFit f = FitWeibull(x);
  double a = std::log(0.1), b = std::log(100.0);
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 200; ++it) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (WeibullProfileLogLikelihood(x, std::exp(c)) > WeibullProfileLogLikelihood(x, std::exp(d))) {
      b = d;
    } else {
      a = c;
    }
  }
  EXPECT_NEAR(f.modulus / std::exp(0.5 * (a + b)), 1.0, 1e-6);
  const double top = WeibullProfileLogLikelihood(x, f.modulus);
  EXPECT_NEAR(top - WeibullProfileLogLikelihood(x, f.modulus_low), 0.5 * 3.841459, 1e-6);
  EXPECT_NEAR(top - WeibullProfileLogLikelihood(x, f.modulus_high), 0.5 * 3.841459, 1e-6);
  // eta0 at the optimum: (sum x^m / n)^(1/m).
  double s = 0;
  for (const double v : x) s += std::pow(v, f.modulus);
  EXPECT_NEAR(f.scale / std::pow(s / static_cast<double>(x.size()), 1 / f.modulus), 1.0, 1e-6);
}

// Coverage: of 400 samples of 30 strengths (m = 5), the 95 % interval holds the true m in
// 95 % +- 3 binomial standard deviations (1.1 %) of them.
TEST(WeibullFit, IntervalCoversAtItsConfidence) {
  int covered = 0;
  for (int k = 0; k < 400; ++k) {
    const WeibullFit f = FitWeibull(Draw(50e6, 5, 30, 1000 + static_cast<std::uint64_t>(k)));
    covered += f.modulus_low <= 5 && 5 <= f.modulus_high ? 1 : 0;
  }
  EXPECT_NEAR(covered / 400.0, 0.95, 3 * std::sqrt(0.95 * 0.05 / 400));
}

TEST(WeibullFit, TooFewStrengthsIsAnInputError) {
  EXPECT_THROW(FitWeibull({1.0, 2.0}), core::InputError);
  EXPECT_THROW(FitWeibull({1.0, std::nan(""), -1.0, 2.0}), core::InputError);
  // Non-finite values are left out, not fitted.
  const WeibullFit f = FitWeibull({1.0, 1.2, std::nan(""), 0.9, 1.1});
  EXPECT_EQ(f.samples, 4u);
  // Equal strengths: no scatter, an unbounded modulus.
  EXPECT_TRUE(std::isinf(FitWeibull({2.0, 2.0, 2.0}).modulus));
}

TEST(Study, CrackStartByItsPlaceOnTheLoadingAxis) {
  EXPECT_EQ(ClassifyCrackStart(std::nullopt, 1.0), CrackStart::kNone);
  EXPECT_EQ(ClassifyCrackStart(Vec3{0.5, 0.1, 0}, 1.0), CrackStart::kCentre);
  EXPECT_EQ(ClassifyCrackStart(Vec3{0.0, -0.5, 0}, 1.0), CrackStart::kBetween);
  EXPECT_EQ(ClassifyCrackStart(Vec3{0.0, 0.9, 0}, 1.0), CrackStart::kContact);
  EXPECT_EQ(ClassifyCrackStart(Vec3{0.0, -0.7, 0}, 1.0), CrackStart::kContact);
}

// A chain of breaks along the loading axis is one crack of tortuosity 1; a zigzag whose bins'
// centres alternate between x = -a and x = +a, bins w apart, has tortuosity
// sqrt((2a)^2 + w^2) / w over the chord (its ends at the same x for an odd number of bins).
TEST(Study, TortuosityOfStraightAndZigzagCracks) {
  const double d = 1.0, w = 2 * d;  // bins of two diameters
  std::vector<BreakEvent> straight, zigzag;
  for (std::uint32_t k = 0; k < 21; ++k) {
    BreakEvent e;
    e.particle_i = k;
    e.particle_j = k + 1;
    e.position = {0.0, (k + 0.5) * w, 0};
    straight.push_back(e);
    e.position = {k % 2 == 0 ? -0.75 : 0.75, (k + 0.5) * w, 0};
    zigzag.push_back(e);
  }
  // A stray break elsewhere is not part of the main crack.
  BreakEvent stray;
  stray.particle_i = 50;
  stray.particle_j = 51;
  stray.position = {5, 5, 0};
  straight.push_back(stray);
  const CrackPath s = MainCrack(straight, 60, d);
  EXPECT_EQ(s.breaks, 21u);
  EXPECT_NEAR(s.tortuosity, 1.0, 1e-12);
  const CrackPath z = MainCrack(zigzag, 60, d);
  EXPECT_NEAR(z.tortuosity, 20 * std::hypot(1.5, w) / (20 * w), 1e-12);
  EXPECT_TRUE(std::isnan(MainCrack({}, 10, d).tortuosity));
}

}  // namespace
}  // namespace rocklab::dem
