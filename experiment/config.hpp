// The configs of `rocklab experiment` (a dynamic test's gauge record and frames joined on one
// clock) and `rocklab synth experiment` (a virtual one: keys in docs/experiment.md).
#pragma once

#include <filesystem>

#include "core/config.hpp"

namespace rocklab::experiment {

struct ExperimentConfig {
  std::filesystem::path shpb;   // the reduce config (it names the gauge CSV)
  std::filesystem::path dic;    // the track config (it names the frames and the DIC gauges)
  double frame_rate = 0.0;      // frames per second of the camera
  double trigger_offset = 0.0;  // s, time of frame 0 on the gauge (recorder) clock
  static void Describe(core::Schema<ExperimentConfig>& s);
};

struct ExperimentSynthConfig {
  std::filesystem::path bar;  // a `rocklab synth shpb` config
  std::filesystem::path
      speckle;  // a `rocklab synth speckle` config: camera, pattern, field at the peak, crack
  double trigger_offset = 0.0;  // s, time of frame 0 on the gauge clock
  double crack_stress_fraction =
      0.9;  // the crack opens when the stress first reaches this fraction of its peak
  static void Describe(core::Schema<ExperimentSynthConfig>& s);
};

}  // namespace rocklab::experiment
