#include "apps/shpb_command.hpp"

#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "core/output_folder.hpp"
#include "shpb/record.hpp"
#include "shpb/reduce.hpp"
#include "shpb/report.hpp"
#include "shpb/virtual_bar.hpp"

namespace rocklab::apps {

namespace {

struct ReduceArgs {
  std::string config;
  std::string out;
};

void RunReduce(const ReduceArgs& args, const AppContext& context) {
  std::vector<std::string> notes;
  shpb::ShpbConfig config;
  const std::filesystem::path input(args.config);
  if (input.extension() == ".raw") {
    config = shpb::ConfigFromLanlRaw(input, notes);
  } else {
    config = core::LoadConfig<shpb::ShpbConfig>(input);
  }
  auto out = core::OutputFolder::Begin(args.out, context.force);
  const shpb::BarRecord record = shpb::LoadRecord(config);
  shpb::ReduceResult result = shpb::Reduce(config, record);
  result.notes.insert(result.notes.begin(), notes.begin(), notes.end());
  shpb::WriteReduction(out, config, record, result);
  out.Commit();
  if (!context.quiet) {
    for (const auto& note : result.notes) std::cerr << "rocklab: note: " << note << '\n';
    std::cout << fmt::format("peak stress {:.4g} MPa at {:.2f} us, strain at peak {:.4g}, "
                             "plateau strain rate {:.4g} /s, F1/F2 at peak {:.3f}\n",
                             result.peak_stress * 1e-6, result.time_of_peak * 1e6, result.strain_at_peak,
                             result.plateau.mean, result.equilibrium_ratio_at_peak);
    if (result.crack_damage_stress) {
      std::cout << fmt::format("crack-damage stress {:.4g} MPa ({:.1f} % of the peak)\n",
                               *result.crack_damage_stress * 1e-6, 100.0 * *result.crack_damage_ratio);
    }
    std::cout << "results in " << out.final_path().string() << '\n';
  }
}

struct SynthArgs {
  std::string config;
  std::string out;
};

void RunSynth(const SynthArgs& args, const AppContext& context) {
  const auto config = core::LoadConfig<shpb::SynthConfig>(args.config);
  auto out = core::OutputFolder::Begin(args.out, context.force);
  const shpb::VirtualTest test = shpb::RunVirtualTest(config);
  shpb::WriteVirtualTest(out, config, test);
  out.Commit();
  if (!context.quiet) {
    const auto truth = shpb::TruthSummary(test, config);
    std::cout << fmt::format("virtual test: true peak stress {:.4g} MPa, plateau strain rate {:.4g} /s{}\n",
                             truth["peak_stress_Pa"].get<double>() * 1e-6,
                             truth["strain_rate_plateau_per_s"].get<double>(),
                             test.clipped ? " (the recorder range clipped the signals)" : "");
    std::cout << "reduce it with: rocklab shpb reduce " << (out.final_path() / "shpb.toml").string()
              << " --out DIR\n";
  }
}

}  // namespace

void RegisterShpb(CLI::App& app, AppContext& context) {
  CLI::App* shpb = app.add_subcommand("shpb", "Split-Hopkinson bar: reduce gauge signals to specimen histories");
  shpb->require_subcommand(1)->fallthrough();
  auto args = std::make_shared<ReduceArgs>();
  CLI::App* reduce = shpb->add_subcommand(
      "reduce", "Stress, strain rate and strain of the specimen from incident and transmitted gauge signals");
  reduce->fallthrough();
  reduce->add_option("config", args->config, "reduce config (TOML), or a LANL .raw file with its own metadata")
      ->required();
  reduce->add_option("--out", args->out, "result folder")->required();
  reduce->callback([args, &context] { RunReduce(*args, context); });
}

void RegisterSynthShpb(CLI::App& synth, AppContext& context) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* cmd = synth.add_subcommand("shpb", "A virtual bar test with known specimen histories (ground truth)");
  cmd->fallthrough();
  cmd->add_option("config", args->config, "synth config (TOML)")->required();
  cmd->add_option("--out", args->out, "result folder")->required();
  cmd->callback([args, &context] { RunSynth(*args, context); });
}

}  // namespace rocklab::apps
