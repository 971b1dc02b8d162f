// rocklab: the command-line front end. It only dispatches subcommands to the libraries and maps
// errors to exit codes: 0 ok, 2 bad input (a config, a data file, an option), 1 a failure while
// running. Errors go to stderr as "rocklab: error: ...".
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "apps/app_context.hpp"
#include "apps/calibrate_command.hpp"
#include "apps/dem_command.hpp"
#include "apps/dic_command.hpp"
#include "apps/experiment_command.hpp"
#include "apps/shpb_command.hpp"
#include "calibrate/config.hpp"
#include "core/error.hpp"
#include "core/machine.hpp"
#include "core/version.hpp"
#include "dem/config.hpp"
#include "dic/config.hpp"
#include "dic/synth_config.hpp"
#include "experiment/config.hpp"
#include "shpb/config.hpp"
#include "shpb/static_analysis.hpp"
#include "shpb/virtual_bar.hpp"

namespace {

constexpr int kExitInput = 2;
constexpr int kExitFailure = 1;

void PrintError(const std::string& message) { std::cerr << "rocklab: error: " << message << '\n'; }

std::string VersionText() { return fmt::format("rocklab {}\n", rocklab::core::kVersion); }

// `rocklab config-keys KIND`: the key table of a config file kind, as docs/ shows it.
void RegisterConfigKeys(CLI::App& app) {
  auto kind = std::make_shared<std::string>();
  CLI::App* keys =
      app.add_subcommand("config-keys", "Print the key table of a config file kind (as in docs/)");
  keys->add_option("kind", *kind,
                   "shpb | synth-shpb | static | dic | synth-speckle | dem | calibrate | "
                   "experiment | synth-experiment")
      ->required()
      ->check(CLI::IsMember({"shpb", "synth-shpb", "static", "dic", "synth-speckle", "dem",
                             "calibrate", "experiment", "synth-experiment"}));
  keys->callback([kind] {
    using rocklab::core::SchemaOf;
    namespace shpb = rocklab::shpb;
    namespace dic = rocklab::dic;
    const std::string& k = *kind;
    std::cout << (k == "shpb"            ? SchemaOf<shpb::ShpbConfig>().Markdown()
                  : k == "static"        ? SchemaOf<shpb::StaticConfig>().Markdown()
                  : k == "dic"           ? SchemaOf<dic::DicConfig>().Markdown()
                  : k == "synth-speckle" ? SchemaOf<dic::SpeckleSynthConfig>().Markdown()
                  : k == "dem"           ? SchemaOf<rocklab::dem::SceneConfig>().Markdown()
                  : k == "calibrate"  ? SchemaOf<rocklab::calibrate::CalibrationConfig>().Markdown()
                  : k == "experiment" ? SchemaOf<rocklab::experiment::ExperimentConfig>().Markdown()
                  : k == "synth-experiment"
                      ? SchemaOf<rocklab::experiment::ExperimentSynthConfig>().Markdown()
                      : SchemaOf<shpb::SynthConfig>().Markdown());
  });
}

void RegisterCommands(CLI::App& app, rocklab::apps::AppContext& context) {
  rocklab::apps::RegisterShpb(app, context);
  rocklab::apps::RegisterStatic(app, context);
  rocklab::apps::RegisterDic(app, context);
  rocklab::apps::RegisterDem(app, context);
  rocklab::apps::RegisterCalibrate(app, context);
  rocklab::apps::RegisterExperiment(app, context);
  CLI::App* synth =
      app.add_subcommand("synth", "Ground-truth data: virtual tests with known answers");
  synth->require_subcommand(1)->fallthrough();
  rocklab::apps::RegisterSynthShpb(*synth, context);
  rocklab::apps::RegisterSynthStatic(*synth, context);
  rocklab::apps::RegisterSynthSpeckle(*synth, context);
  rocklab::apps::RegisterSynthExperiment(*synth, context);
  RegisterConfigKeys(app);
}

// The parse (which runs the subcommand) with every error mapped to its message and exit code.
int ParseAndRun(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    PrintError(std::string(e.what()) + " (see 'rocklab --help')");
    return kExitInput;
  } catch (const rocklab::core::InputError& e) {
    for (const auto& error : e.errors()) PrintError(error.ToString());
    return kExitInput;
  } catch (const std::bad_alloc&) {
    PrintError("out of memory: the run asked for more memory than this machine could give");
    return kExitFailure;
  } catch (const rocklab::core::NumericalError& e) {
    PrintError(e.what());
    return kExitFailure;
  } catch (const std::exception& e) {
    PrintError(e.what());
    return kExitFailure;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rocklab: reduce Split-Hopkinson bar and high-speed camera records, simulate rock tests "
      "with a heterogeneous bonded-particle DEM, and calibrate the DEM to the lab.",
      "rocklab"};
  app.set_version_flag("--version", VersionText(), "Print the version and exit");
  rocklab::apps::AppContext context;
  app.add_flag("-q,--quiet", context.quiet, "No progress output");
  app.add_flag("-f,--force", context.force, "Replace an existing output folder");
  app.add_flag("--allow-long", context.allow_long,
               "Run a DEM scene past 1e9 steps or a day of CPU");
  app.add_option("--threads", context.threads,
                 "Threads for the parallel work of any subcommand: DEM steps, DIC matching, study "
                 "and calibration runs at a time (0: OMP_NUM_THREADS, else one per core)")
      ->check(CLI::Range(0, 4096))
      ->each([](const std::string& n) {
        if (std::stoi(n) > 0) rocklab::core::SetDefaultThreads(std::stoi(n));
      });
  app.require_subcommand(0, 1);
  RegisterCommands(app, context);
  app.footer("Exit codes: 0 ok, 2 bad input, 1 failure while running.");
  const int code = ParseAndRun(app, argc, argv);
  if (code == 0 && argc == 1) std::cout << app.help();
  return code;
}
