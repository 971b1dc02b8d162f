// A dynamic test's gauge record and frame sequence joined on one clock (`rocklab experiment`):
// the bars' stress at every frame, the crack onset the DIC sees turned into a crack time and a
// crack-damage stress, the DIC gauges' strain rates against the bars', and the report page.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/output_folder.hpp"
#include "core/progress.hpp"
#include "dic/config.hpp"
#include "dic/sequence.hpp"
#include "experiment/config.hpp"
#include "shpb/config.hpp"
#include "shpb/record.hpp"
#include "shpb/reduce.hpp"

namespace rocklab::experiment {

// Everything an experiment reads, loaded and checked before anything is written.
struct PreparedExperiment {
  std::filesystem::path config_path;
  ExperimentConfig config;
  shpb::ShpbConfig shpb;
  dic::DicConfig dic;  // with the experiment's frame rate and trigger offset
  shpb::BarRecord record;
  dic::Sequence sequence;
  shpb::ReduceResult bars;  // the reduction without a crack time
  std::vector<std::string> notes;
  std::vector<std::filesystem::path> inputs;  // every file read, for the output folder's checks
};

// InputError (naming the file and key) for a config, record or frame problem, and when the
// frames end before the bars' stress peak (the frame rate or trigger offset cannot be right).
PreparedExperiment PrepareExperiment(const std::filesystem::path& config_path);

struct ExperimentOutcome {
  shpb::ReduceResult bars;  // with the DIC's crack time when it found one
  std::optional<int> crack_onset_frame;
  nlohmann::json results;  // summary.json's results
  std::vector<std::string> notes;
};

// Tracks the frames (out/dic), reduces the bars with the crack time (out/shpb), and writes
// experiment.csv, summary.json, history.png, stress_strain.png and report.png into `out` (not
// committed). InputError when the crack comes before the specimen is loaded.
ExperimentOutcome RunExperiment(const PreparedExperiment& prepared, const core::OutputFolder& out,
                                core::Progress& progress);

}  // namespace rocklab::experiment
