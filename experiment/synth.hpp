// A virtual experiment: a virtual-bar record and a speckle sequence of the same specimen on one
// clock, with the crack opening when the specimen's stress first reaches a fraction of its peak
// (what `rocklab synth experiment` writes; the truth in its summary.json).
#pragma once

#include <string>

#include "core/output_folder.hpp"
#include "experiment/config.hpp"

namespace rocklab::experiment {

// The specimen's true history as the camera's frames sample it.
struct VirtualTruth {
  double peak_stress = 0.0;   // Pa
  double time_of_peak = 0.0;  // s, gauge clock
  double crack_time = 0.0;    // s
  double crack_stress = 0.0;  // Pa
  int crack_onset_frame = 0;  // the first frame that shows the crack
  int frames = 0;
};

// Checks that the frames cover the peak and the crack (InputError naming trigger_offset when
// not; field.kind and crack.enabled of the speckle config when they cannot show the bar's
// specimen), then writes bar/ (the record and its shpb.toml), camera/ (frames and dic.toml with
// the lab's virtual gauges), experiment.toml and summary.json into `out` (not committed).
// `config_name` is the config's file name, quoted in experiment.toml's comment.
VirtualTruth WriteVirtualExperiment(const ExperimentSynthConfig& config,
                                    const std::string& config_name, const core::OutputFolder& out);

}  // namespace rocklab::experiment
