#include "core/rng.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <set>
#include <vector>

namespace rocklab::core {
namespace {

// Published first output of SplitMix64 from state 0 (Vigna's splitmix64.c).
TEST(Rng, SplitMixMatchesReference) {
  std::uint64_t state = 0;
  EXPECT_EQ(SplitMix64(state), 0xe220a8397b1dcdafULL);
}

// Expected words from an independent Python transcription of xoshiro256** (Blackman & Vigna's
// xoshiro256starstar.c) seeded by four SplitMix64 outputs from state 42.
TEST(Rng, XoshiroMatchesReferenceSequence) {
  Rng rng(42);
  EXPECT_EQ(rng.Next(), 0x15780b2e0c2ec716ULL);
  EXPECT_EQ(rng.Next(), 0x6104d9866d113a7eULL);
  EXPECT_EQ(rng.Next(), 0xae17533239e499a1ULL);
  Rng again(42);
  EXPECT_DOUBLE_EQ(again.Uniform(), 0.08386297105988216);  // (word >> 11) * 2^-53
}

TEST(Rng, SameSeedSameSequenceDifferentSeedDifferent) {
  Rng a(7), b(7), c(8);
  bool all_equal_c = true;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.Next();
    EXPECT_EQ(x, b.Next());
    all_equal_c = all_equal_c && x == c.Next();
  }
  EXPECT_FALSE(all_equal_c);
}

TEST(Rng, StreamsDependOnlyOnSeedAndPath) {
  Rng root(2024);
  const Rng fresh = root.Stream("grain", 5);
  for (int i = 0; i < 10; ++i) root.Next();  // draws on the parent do not move its streams
  Rng later = root.Stream("grain", 5);
  Rng copy = fresh;
  for (int i = 0; i < 20; ++i) EXPECT_EQ(copy.Next(), later.Next());
  // Different names, indices and nesting give different streams.
  std::set<std::uint64_t> firsts;
  for (std::uint64_t i = 0; i < 1000; ++i) firsts.insert(root.Stream("grain", i).Next());
  firsts.insert(root.Stream("particle", 0).Next());
  firsts.insert(root.Stream("grain").Stream("grain").Next());
  EXPECT_EQ(firsts.size(), 1002u);
}

TEST(Rng, StreamsGiveSameValuesOnAnyThreadCount) {
  const Rng root(99);
  auto draw = [&](int threads) {
    std::vector<double> values(512);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 7)
    for (int i = 0; i < 512; ++i) {
      Rng r = root.Stream("replicate", static_cast<std::uint64_t>(i));
      values[static_cast<std::size_t>(i)] = r.Weibull(12e6, 6.0) + r.Normal();
    }
    return values;
  };
  EXPECT_EQ(draw(1), draw(2));
}

// Moments against their exact values, at 5 standard errors for n = 200000.
TEST(Rng, DistributionsHaveTheirMoments) {
  Rng rng(1);
  constexpr int kN = 200000;
  double sum_u = 0.0, sum_n = 0.0, sum_n2 = 0.0, sum_w = 0.0;
  const double scale = 2.0, shape = 3.0;
  for (int i = 0; i < kN; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum_u += u;
    const double z = rng.Normal();
    sum_n += z;
    sum_n2 += z * z;
    sum_w += rng.Weibull(scale, shape);
  }
  const double se = 1.0 / std::sqrt(kN);
  EXPECT_NEAR(sum_u / kN, 0.5, 5 * se * std::sqrt(1.0 / 12.0));
  EXPECT_NEAR(sum_n / kN, 0.0, 5 * se);
  EXPECT_NEAR(sum_n2 / kN, 1.0, 5 * se * std::sqrt(2.0));
  // Weibull mean eta0 Gamma(1 + 1/m), variance eta0^2 (Gamma(1 + 2/m) - Gamma(1 + 1/m)^2).
  const double mean = scale * std::tgamma(1.0 + 1.0 / shape);
  const double sd = scale * std::sqrt(std::tgamma(1.0 + 2.0 / shape) -
                                      std::pow(std::tgamma(1.0 + 1.0 / shape), 2));
  EXPECT_NEAR(sum_w / kN, mean, 5 * se * sd);
}

TEST(Rng, BelowIsUnbiasedAndInRange) {
  Rng rng(3);
  std::vector<int> counts(6, 0);
  constexpr int kN = 60000;
  for (int i = 0; i < kN; ++i) {
    const auto k = rng.Below(6);
    ASSERT_LT(k, 6u);
    ++counts[k];
  }
  // Chi-square with 5 degrees of freedom; 20.5 is its 0.999 quantile.
  double chi2 = 0.0;
  for (int c : counts) chi2 += (c - kN / 6.0) * (c - kN / 6.0) / (kN / 6.0);
  EXPECT_LT(chi2, 20.5);
}

TEST(Rng, WeibullWithHugeShapeIsItsScale) {
  Rng rng(5);
  for (int i = 0; i < 1000; ++i) EXPECT_NEAR(rng.Weibull(12e6, 1e6) / 12e6, 1.0, 1e-4);
}

}  // namespace
}  // namespace rocklab::core
