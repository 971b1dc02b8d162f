#include "core/fft.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rocklab::core {
namespace {

// A cosine of k cycles over n samples puts n/2 in bin k (DFT definition).
TEST(Fft, CosinePutsItsAmplitudeInItsBin) {
  const std::size_t n = 360;
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i)
    s[i] = std::cos(2 * std::numbers::pi * 7.0 * static_cast<double>(i) / n);
  const auto bins = ForwardReal(s);
  ASSERT_EQ(bins.size(), n / 2 + 1);
  EXPECT_NEAR(bins[7].real(), n / 2.0, 1e-9);
  EXPECT_NEAR(std::abs(bins[6]), 0.0, 1e-9);
}

TEST(Fft, InverseUndoesForward) {
  std::vector<double> s(1000);
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = std::sin(0.01 * static_cast<double>(i * i));
  const auto back = InverseReal(ForwardReal(s), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) ASSERT_NEAR(back[i], s[i], 1e-12);
}

TEST(Fft, NiceSizesHaveOnlySmallFactors) {
  EXPECT_EQ(NiceFftSize(1), 1u);
  EXPECT_EQ(NiceFftSize(7), 8u);
  EXPECT_EQ(NiceFftSize(1001), 1024u);
  EXPECT_EQ(NiceFftSize(2 * 30001), 60750u);  // 2 x 3^5 x 5^3
}

}  // namespace
}  // namespace rocklab::core
