#include "experiment/config.hpp"

namespace rocklab::experiment {

void ExperimentConfig::Describe(core::Schema<ExperimentConfig>& s) {
  s.Field("shpb", &ExperimentConfig::shpb,
          "the `rocklab shpb reduce` config of the test (it names the gauge CSV)")
      .Required();
  s.Field("dic", &ExperimentConfig::dic,
          "the `rocklab dic track` config of its frames (it names the frames and the DIC gauges)")
      .Required();
  s.Field("frame_rate", &ExperimentConfig::frame_rate,
          "frames per second of the camera (it replaces the dic config's)")
      .Unit("1/s")
      .Required()
      .Above(0);
  s.Field("trigger_offset", &ExperimentConfig::trigger_offset,
          "time of frame 0 on the gauge (recorder) clock")
      .Unit("s")
      .Required();
}

void ExperimentSynthConfig::Describe(core::Schema<ExperimentSynthConfig>& s) {
  s.Field("bar", &ExperimentSynthConfig::bar,
          "a `rocklab synth shpb` config: bars, striker, specimen and its law")
      .Required();
  s.Field("speckle", &ExperimentSynthConfig::speckle,
          "a `rocklab synth speckle` config: camera, pattern, field kind (brazilian for a disc, "
          "strain for a cylinder), crack")
      .Required();
  s.Field("trigger_offset", &ExperimentSynthConfig::trigger_offset,
          "time of frame 0 on the gauge clock")
      .Unit("s");
  s.Field("crack_stress_fraction", &ExperimentSynthConfig::crack_stress_fraction,
          "the crack opens when the specimen's stress first reaches this fraction of its peak")
      .Above(0)
      .Max(1);
}

}  // namespace rocklab::experiment
