#include "shpb/bridge.hpp"

#include <gtest/gtest.h>

namespace rocklab::shpb {
namespace {

TEST(Bridge, FactorsFollowTheBridgeEquations) {
  GaugeChain c{Bridge::kQuarter, 2.0, 10.0, 100.0, 0.0, 0.3};
  // quarter: eps = 4 V / (GF G Vex)
  EXPECT_DOUBLE_EQ(StrainPerVolt(c), 4.0 / (2.0 * 100.0 * 10.0));
  c.bridge = Bridge::kHalf;
  EXPECT_DOUBLE_EQ(StrainPerVolt(c), 2.0 / (2.0 * 100.0 * 10.0));
  c.bridge = Bridge::kFull;
  EXPECT_DOUBLE_EQ(StrainPerVolt(c), 2.0 / (2.0 * 100.0 * 10.0 * 1.3));
  c.bridge = Bridge::kCalibrated;
  c.strain_per_volt = 5.01e-4;
  EXPECT_DOUBLE_EQ(StrainPerVolt(c), 5.01e-4);
}

// LANL's record: strain = V (2/GF) / (gain x excitation), GF 2.061, gain 200, 8 V (its README);
// 3.2 V of incident plateau is then 1.94e-3.
TEST(Bridge, HalfBridgeIsHopPyBarsConversion) {
  const GaugeChain c{Bridge::kHalf, 2.061, 8.0, 200.0, 0.0, 0.33};
  EXPECT_NEAR(3.2 * StrainPerVolt(c), 1.94e-3, 1e-5);
}

TEST(Bridge, NamesRoundTrip) {
  for (const auto& [value, name] : core::EnumNames<Bridge>::kValues) {
    EXPECT_EQ(core::EnumFromString<Bridge>(name), value);
  }
}

}  // namespace
}  // namespace rocklab::shpb
