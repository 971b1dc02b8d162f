// Every config the project ships (all 34 in data_synthetic/) survives the schema's own writer:
// LoadConfig, ConfigToToml, parse again, and the effective configuration (the summary.json echo,
// defaults included) is the same, value for value. This is what lets one module hand another a
// typed config and a generator write the file a user would, without a key spelled twice.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "calibrate/config.hpp"
#include "core/config.hpp"
#include "dem/config.hpp"
#include "dic/config.hpp"
#include "dic/synth_config.hpp"
#include "experiment/config.hpp"
#include "shpb/config.hpp"
#include "shpb/static_analysis.hpp"
#include "shpb/static_synth.hpp"
#include "shpb/virtual_bar.hpp"

namespace rocklab {
namespace {

const std::filesystem::path kData = std::filesystem::path(ROCKLAB_SOURCE_DIR) / "data_synthetic";

template <class T>
void RoundTrip(const std::filesystem::path& relative) {
  const std::filesystem::path file = kData / relative;
  SCOPED_TRACE(file.string());
  const T loaded = core::LoadConfig<T>(file);
  const std::string text = core::ConfigToToml(loaded, "written back");
  T again;
  ASSERT_NO_THROW(again = core::ParseConfig<T>(
                      core::ConfigDocument::Parse(text, "written", file.parent_path())))
      << text;
  EXPECT_EQ(core::ConfigToJson(again), core::ConfigToJson(loaded)) << text;
}

TEST(ConfigRoundTrip, EveryShippedConfig) {
  RoundTrip<dic::SpeckleSynthConfig>("dic/disc/synth.toml");
  RoundTrip<dic::SpeckleSynthConfig>("dic/strain/synth.toml");
  RoundTrip<dic::SpeckleSynthConfig>("experiment/disc/speckle.toml");
  RoundTrip<dic::SpeckleSynthConfig>("experiment/cylinder/speckle.toml");
  for (const char* c : {"disc", "cylinder"}) {
    RoundTrip<experiment::ExperimentSynthConfig>(std::string("experiment/") + c + "/synth.toml");
    RoundTrip<experiment::ExperimentConfig>(std::string("experiment/") + c +
                                            "/virtual/experiment.toml");
  }
  RoundTrip<dic::DicConfig>("experiment/disc/virtual/camera/dic.toml");
  RoundTrip<dic::DicConfig>("experiment/cylinder/virtual/camera/dic.toml");
  RoundTrip<shpb::ShpbConfig>("experiment/disc/virtual/bar/shpb.toml");
  RoundTrip<shpb::ShpbConfig>("experiment/cylinder/virtual/bar/shpb.toml");
  for (const char* f :
       {"shpb/cylinder/synth.toml", "shpb/shaped/synth.toml", "shpb/disc/synth.toml",
        "shpb/scope/synth.toml", "experiment/disc/bar.toml", "experiment/cylinder/bar.toml"}) {
    RoundTrip<shpb::SynthConfig>(f);
  }
  RoundTrip<shpb::StaticSynthConfig>("static/uct/synth.toml");
  RoundTrip<shpb::StaticSynthConfig>("static/bdt/synth.toml");
  for (const char* f :
       {"dem/bdt_grains/scene.toml", "dem/bdt_random/scene.toml", "dem/shpb_bdt/scene.toml",
        "dem/uct/scene.toml", "dem/shpb_uct/scene.toml", "dem/rock/bdt.toml", "dem/rock/uct.toml",
        "dem/bdt/scene.toml", "calibrate/bdt/scene.toml", "calibrate/rock/bdt.toml",
        "calibrate/bench/bdt.toml", "calibrate/bench/uct.toml"}) {
    RoundTrip<dem::SceneConfig>(f);
  }
  RoundTrip<calibrate::CalibrationConfig>("calibrate/rock/calibrate.toml");
  RoundTrip<calibrate::CalibrationConfig>("calibrate/bdt/calibrate.toml");
}

}  // namespace
}  // namespace rocklab
