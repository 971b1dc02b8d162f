#include "apps/calibrate_command.hpp"

#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "calibrate/dem_simulator.hpp"
#ifdef ROCKLAB_WITH_MPI
#include "calibrate/mpi.hpp"
#endif
#include "calibrate/run.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"

namespace rocklab::apps {

namespace {

namespace fs = std::filesystem;

struct Args {
  std::string config, out, resume;
};

void Print(const calibrate::CalibrationOutcome& c, const fs::path& dir) {
  const calibrate::SearchResult& r = c.search;
  for (const std::string& note : r.notes) std::cerr << "rocklab: note: " << note << '\n';
  const calibrate::Evaluation& best = r.evaluations[r.best];
  std::cout << fmt::format(
      "{} evaluations ({} from the journal, {} failed), stopped by {}: J = {:.4g} (scatter "
      "{:.2g})\n",
      r.evaluations.size(), r.reused, c.failed, r.stopped_by, best.objective, best.scatter);
  for (std::size_t k = 0; k < c.parameters.size(); ++k)
    std::cout << fmt::format("  {} = {:.6g}\n", c.parameters[k].Label(), best.values[k]);
  for (const auto& a : c.results["targets"]) {
    std::cout << fmt::format("  {}: {:.5g} against {:.5g} +- {:.3g}\n",
                             a["name"].get<std::string>(), a["achieved"].get<double>(),
                             a["measured"].get<double>(), a["uncertainty"].get<double>());
  }
  std::cout << "results in " << dir.string() << '\n';
}

void CheckArgs(const Args& args) {
  if (!args.resume.empty() && (!args.config.empty() || !args.out.empty())) {
    throw core::InputError(core::Error{core::Location{"--resume", 0, 0, {}},
                                       "--resume takes the folder alone",
                                       "rocklab calibrate --resume DIR"});
  }
  if (args.resume.empty() && (args.config.empty() || args.out.empty())) {
    throw core::InputError(core::Error{core::Location{"calibrate", 0, 0, {}},
                                       "a config and --out are needed",
                                       "rocklab calibrate CONFIG --out DIR, or --resume DIR"});
  }
}

// A new calibration, or the resumed one.
void Run(const Args& args, const AppContext& context, const calibrate::Dispatch& dispatch) {
  auto progress = context.MakeProgress();
  const calibrate::CalibrationSettings settings{context.allow_long, false, dispatch, {}};
  const calibrate::CalibrationOutcome c =
      args.resume.empty()
          ? calibrate::StartCalibration(args.config, args.out, context.force, settings, *progress)
          : calibrate::ResumeCalibration(args.resume, settings, *progress);
  if (!context.quiet) Print(c, args.resume.empty() ? args.out : args.resume);
}

#ifdef ROCKLAB_WITH_MPI
// An MPI worker rank: the same problem, its evaluations from rank 0.
void ServeRank(const Args& args, const AppContext& context, calibrate::MpiSession& mpi) {
  const calibrate::CalibrationFolder f =
      args.resume.empty()
          ? calibrate::CalibrationFolder{fs::path(args.out), fs::absolute(args.config),
                                         core::ReadInputFile(args.config, "config file")}
          : calibrate::CalibrationFolder::Resume(args.resume);
  const calibrate::CalibrationConfig config = f.Parse();
  const auto parameters = calibrate::ParametersOf(config);
  const auto targets = calibrate::TargetsOf(config);
  calibrate::DemSimulator simulator(targets, parameters,
                                    calibrate::RunOptionsOf(config, context.allow_long));
  mpi.Serve(simulator, parameters, targets, config.calibration.realisations,
            config.calibration.seed);
}
#endif

void Command(const Args& args, const AppContext& context) {
  CheckArgs(args);
  calibrate::Dispatch dispatch;
#ifdef ROCKLAB_WITH_MPI
  std::unique_ptr<calibrate::MpiSession> mpi;
  if (calibrate::MpiSession::Launched()) {
    mpi = std::make_unique<calibrate::MpiSession>();
    if (mpi->size() > 1 && mpi->rank() > 0) return ServeRank(args, context, *mpi);
    if (mpi->size() > 1) dispatch = mpi->Driver();
  }
  // Rank 0 tells the workers to stop however the calibration ends.
  struct Stop {
    calibrate::MpiSession* s;
    ~Stop() {
      if (s != nullptr && s->size() > 1) s->StopWorkers();
    }
  } stop{mpi.get()};
#endif
  Run(args, context, dispatch);
}

// Hidden: a worker process of a calibration's DEM runs (calibrate/dem_simulator.hpp). Its
// replies go to the stdout it was started with; anything else written to stdout goes to stderr.
// It ends at the end of its input, which is also when the calibration that started it ends.
void RegisterWorker(CLI::App& app) {
  CLI::App* worker = app.add_subcommand(
      "calibrate-worker", "serves the DEM runs of rocklab calibrate on stdin and stdout");
  worker->group("");
  worker->callback([] { calibrate::ServeDemRunsOnStdio(); });
}

}  // namespace

void RegisterCalibrate(CLI::App& app, AppContext& context) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Tune DEM scene keys until the simulated readings match measured ones");
  cmd->fallthrough();
  cmd->add_option("config", args->config, "calibration config (TOML)");
  cmd->add_option("--out", args->out,
                  "calibration folder (its journal checkpoints every evaluation)");
  cmd->add_option("--resume", args->resume,
                  "continue the calibration in this folder after a crash or a kill");
  cmd->callback([args, &context] { Command(*args, context); });
  RegisterWorker(app);
}

}  // namespace rocklab::apps
