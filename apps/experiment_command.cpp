#include "apps/experiment_command.hpp"

#include <fmt/format.h>

#include <iostream>

#include "core/output_folder.hpp"
#include "experiment/config.hpp"
#include "experiment/run.hpp"
#include "experiment/synth.hpp"

namespace rocklab::apps {

namespace {

void RunSynthExperiment(const ConfigArgs& args, const AppContext& context) {
  const auto config = core::LoadConfig<experiment::ExperimentSynthConfig>(args.config);
  auto out =
      core::OutputFolder::Begin(args.out, context.force, {args.config, config.bar, config.speckle});
  const experiment::VirtualTruth t = experiment::WriteVirtualExperiment(
      config, std::filesystem::path(args.config).filename().string(), out);
  out.Commit();
  if (!context.quiet) {
    std::cout << fmt::format(
        "virtual experiment: peak {:.4g} MPa at {:.4g} us, crack at {:.4g} us ({:.4g} MPa), first "
        "in frame {} of {}\n",
        1e-6 * t.peak_stress, 1e6 * t.time_of_peak, 1e6 * t.crack_time, 1e-6 * t.crack_stress,
        t.crack_onset_frame, t.frames);
    std::cout << "run it with: rocklab experiment "
              << (out.final_path() / "experiment.toml").string() << " --out DIR\n";
  }
}

void RunExperiment(const ConfigArgs& args, const AppContext& context) {
  const experiment::PreparedExperiment prepared = experiment::PrepareExperiment(args.config);
  core::CheckOutputApart(args.out, prepared.inputs);
  auto out = core::OutputFolder::Begin(args.out, context.force, prepared.inputs);
  auto progress = context.MakeProgress();
  const experiment::ExperimentOutcome r = experiment::RunExperiment(prepared, out, *progress);
  out.Commit();
  if (context.quiet) return;
  for (const auto& note : r.notes) std::cerr << "rocklab: note: " << note << '\n';
  std::cout << fmt::format("peak stress {:.4g} MPa at {:.4g} us, plateau strain rate {:.4g} /s\n",
                           1e-6 * r.bars.peak_stress, 1e6 * r.bars.time_of_peak,
                           r.bars.plateau.mean);
  if (r.crack_onset_frame) {
    std::cout << fmt::format(
        "crack: first seen in frame {}, at {:.4g} us on the gauge clock (+- half a frame); "
        "crack-damage stress "
        "{:.4g} MPa ({:.1f} % of the peak)\n",
        *r.crack_onset_frame, 1e6 * *r.bars.crack_time, 1e-6 * *r.bars.crack_damage_stress,
        100 * *r.bars.crack_damage_ratio);
  }
  const nlohmann::json& ratios = r.results["dic_over_bar_strain_rate"];
  for (auto it = ratios.begin(); it != ratios.end(); ++it) {
    if (!it.value().is_null())
      std::cout << fmt::format("DIC gauge {}: strain rate {:.3f} x the bars'\n", it.key(),
                               it.value().get<double>());
  }
  std::cout << "results in " << out.final_path().string() << '\n';
}

}  // namespace

void RegisterExperiment(CLI::App& app, AppContext& context) {
  AddConfigCommand(app, "experiment",
                   "A dynamic test's gauge record and frames on one clock: stress against DIC "
                   "strain, crack onset, crack-damage stress",
                   "experiment config (TOML)",
                   [&context](const ConfigArgs& args) { RunExperiment(args, context); });
}

void RegisterSynthExperiment(CLI::App& synth, AppContext& context) {
  AddConfigCommand(synth, "experiment",
                   "A virtual experiment: bar record and speckle frames of one specimen with a "
                   "crack at a known time",
                   "synth experiment config (TOML)",
                   [&context](const ConfigArgs& args) { RunSynthExperiment(args, context); });
}

}  // namespace rocklab::apps
