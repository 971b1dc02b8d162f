// The experiment pipeline called as a library: what `rocklab experiment` and `rocklab synth
// experiment` do, without the executable.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/output_folder.hpp"
#include "core/progress.hpp"
#include "dic/config.hpp"
#include "experiment/config.hpp"
#include "experiment/run.hpp"
#include "experiment/series.hpp"
#include "experiment/synth.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::experiment {
namespace {

const std::filesystem::path kData =
    std::filesystem::path(ROCKLAB_SOURCE_DIR) / "data_synthetic/experiment";

// Linear interpolation and the least-squares slope against values worked by hand.
TEST(Series, InterpolateAndSlope) {
  const std::vector<double> t = {0.0, 1.0, 3.0};
  const std::vector<double> y = {1.0, 3.0, 4.0};
  EXPECT_DOUBLE_EQ(Interpolate(t, y, 2.0), 3.5);
  EXPECT_TRUE(std::isnan(Interpolate(t, y, 3.5)));
  // y = 2 + 0.5 t exactly, then with residuals +-0.1 that cancel in the slope's numerator.
  EXPECT_DOUBLE_EQ(Slope({0, 1, 2, 3}, {2, 2.5, 3, 3.5}), 0.5);
  EXPECT_NEAR(Slope({0, 1, 2, 3}, {2.1, 2.4, 2.9, 3.6}), 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(Slope({0, 1}, {0, 1})));
}

// The virtual experiment written through the library: its camera config reads back with the
// two gauges across and along the loaded diameter, and its experiment.toml names both halves.
TEST(VirtualExperiment, WritesConfigsThatReadBack) {
  testing::TempDir dir;
  const auto config = core::LoadConfig<ExperimentSynthConfig>(kData / "disc/synth.toml");
  auto out = core::OutputFolder::Begin(dir / "virtual", false);
  const VirtualTruth truth = WriteVirtualExperiment(config, "synth.toml", out);
  out.Commit();
  // The crack opens at 90 % of the peak, after frame 0 and before the last.
  EXPECT_NEAR(truth.crack_stress / truth.peak_stress, config.crack_stress_fraction, 1e-12);
  EXPECT_GT(truth.crack_onset_frame, 0);
  EXPECT_LT(truth.crack_onset_frame, truth.frames);
  const auto camera = core::LoadConfig<dic::DicConfig>(dir / "virtual/camera/dic.toml");
  ASSERT_EQ(camera.gauge.size(), 2u);
  EXPECT_EQ(camera.gauge[0].name, "horizontal");
  EXPECT_EQ(camera.output.field, dic::OverlayField::kExx);
  const auto run = core::LoadConfig<ExperimentConfig>(dir / "virtual/experiment.toml");
  EXPECT_EQ(run.shpb, dir / "virtual/bar/shpb.toml");
  EXPECT_DOUBLE_EQ(run.trigger_offset, config.trigger_offset);
}

// Frames that end before the bars' peak cannot be on the gauge clock: refused before anything
// is written, naming trigger_offset.
TEST(Experiment, FramesBeforeThePeakAreRefused) {
  testing::TempDir dir;
  const std::filesystem::path virt = kData / "disc/virtual";
  std::ofstream(dir / "early.toml")
      << "shpb = \"" << (virt / "bar/shpb.toml").string() << "\"\ndic = \""
      << (virt / "camera/dic.toml").string() << "\"\nframe_rate = 663000.0\ntrigger_offset = 0.0\n";
  try {
    PrepareExperiment(dir / "early.toml");
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trigger_offset"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("before the stress peak"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rocklab::experiment
