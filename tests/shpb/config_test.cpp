#include "shpb/config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace rocklab::shpb {
namespace {

constexpr const char* kBase = R"(
[bars]
youngs_modulus = 190e9
density = 8000.0
diameter = 0.025
poisson_ratio = 0.29
[gauges]
incident_distance = 1.5
transmitted_distance = 0.5
[signals]
file = "signals.csv"
)";

ShpbConfig Parse(const std::string& extra) {
  return core::ParseConfig<ShpbConfig>(
      core::ConfigDocument::Parse(std::string(kBase) + extra, "shpb.toml", "/d"));
}

std::string Error(const std::string& extra) {
  try {
    Parse(extra);
  } catch (const core::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

TEST(ShpbConfig, IssueExampleParsesWithDerivedQuantities) {
  const ShpbConfig c = Parse("[specimen]\nkind = \"cylinder\"\ndiameter = 0.02\nlength = 0.02\n");
  EXPECT_NEAR(c.bars.WaveSpeed(), std::sqrt(190e9 / 8000.0), 1e-9);
  EXPECT_NEAR(c.bars.Area(), std::numbers::pi * 0.025 * 0.025 / 4, 1e-15);
  EXPECT_EQ(c.signals.file, std::filesystem::path("/d/signals.csv"));
  EXPECT_DOUBLE_EQ(c.specimen.GaugeLength(), 0.02);
  EXPECT_NEAR(c.specimen.StressPerForce(), 1.0 / (std::numbers::pi * 1e-4), 1e-9);
}

TEST(ShpbConfig, DiscStressIsIndirectTensile) {
  const ShpbConfig c = Parse("[specimen]\nkind = \"disc\"\ndiameter = 0.04\nthickness = 0.02\n");
  EXPECT_NEAR(c.specimen.StressPerForce(), 2.0 / (std::numbers::pi * 0.04 * 0.02), 1e-9);  // (3.2)
  EXPECT_DOUBLE_EQ(c.specimen.GaugeLength(), 0.04);
}

TEST(ShpbConfig, GeometryThatDoesNotFitTheKindIsAnError) {
  EXPECT_NE(Error("[specimen]\nkind = \"disc\"\ndiameter = 0.04\nlength = 0.02\n")
                .find("a disc needs its thickness"),
            std::string::npos);
  EXPECT_NE(Error("[specimen]\nkind = \"cylinder\"\ndiameter = 0.04\n")
                .find("a cylinder needs its length"),
            std::string::npos);
}

TEST(ShpbConfig, CalibratedVoltsWithoutFactorIsAnError) {
  try {
    core::ParseConfig<ShpbConfig>(core::ConfigDocument::Parse(R"([bars]
youngs_modulus = 1
density = 1
diameter = 1
[gauges]
incident_distance = 1
transmitted_distance = 1
[specimen]
diameter = 0.02
length = 0.02
[signals]
file = "s.csv"
units = "volt"
bridge = "calibrated"
)",
                                                              "shpb.toml"));
    FAIL() << "expected an InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("strain per volt"), std::string::npos) << e.what();
  }
}

TEST(ShpbConfig, MissingKeysAndBadValuesAllReported) {
  try {
    core::ParseConfig<ShpbConfig>(core::ConfigDocument::Parse(R"([bars]
youngs_modulus = -1
[gauges]
incident_distance = 1
[specimen]
diameter = 0.02
length = 0.02
[signals]
file = "s.csv"
units = "volts"
)",
                                                              "shpb.toml"));
    FAIL() << "expected an InputError";
  } catch (const core::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bars.youngs_modulus = -1: must be > 0"), std::string::npos) << m;
    EXPECT_NE(m.find("missing required key 'bars.density'"), std::string::npos) << m;
    EXPECT_NE(m.find("missing required key 'gauges.transmitted_distance'"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean \"volt\"?"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace rocklab::shpb
