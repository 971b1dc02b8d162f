#include "apps/calibrate_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "calibrate/config.hpp"
#include "calibrate/dem_simulator.hpp"
#include "calibrate/history.hpp"
#ifdef ROCKLAB_WITH_MPI
#include "calibrate/mpi.hpp"
#endif
#include "calibrate/problem.hpp"
#include "calibrate/strategy.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/file_lock.hpp"
#include "core/input_file.hpp"
#include "core/output_folder.hpp"
#include "core/plot.hpp"

namespace rocklab::apps {

namespace {

namespace fs = std::filesystem;

// The calibration folder: written in place (not staged), because its journal must outlive a
// kill; resume.json names the config and holds its text, so that a resume runs the same problem.
// The folder's lock is held for the calibration's life: a second run on it is refused.
struct Folder {
  fs::path dir, config;
  std::string config_text;
};

Folder Start(const std::string& config, const calibrate::CalibrationConfig& parsed,
             const std::string& out, bool force) {
  Folder f{fs::path(out), fs::absolute(config), core::ReadInputFile(config, "config file")};
  std::vector<fs::path> inputs = parsed.Inputs();
  inputs.push_back(f.config);
  core::CheckOutputApart(f.dir, inputs);
  if (fs::exists(f.dir)) {
    if (!force) {
      throw core::InputError(
          core::Error{core::Location{out, 0, 0, {}}, "the output folder exists",
                      "a new folder, --force to replace it, or --resume to continue it"});
    }
    fs::remove_all(f.dir);
  }
  fs::create_directories(f.dir);
  core::WriteFileAtomic(
      f.dir / "resume.json",
      nlohmann::json{{"config", f.config.string()}, {"config_text", f.config_text}}.dump(2) + "\n");
  return f;
}

Folder Resume(const std::string& dir) {
  const fs::path marker = fs::path(dir) / "resume.json";
  if (!fs::exists(marker)) {
    throw core::InputError(core::Error{core::Location{dir, 0, 0, "--resume"},
                                       "not a calibration folder (no resume.json)",
                                       "the --out folder of an interrupted `rocklab calibrate`"});
  }
  const std::string text = core::ReadInputFile(marker, "resume marker");
  Folder f{fs::path(dir), {}, {}};
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    f.config = fs::path(j.at("config").get<std::string>());
    f.config_text = j.at("config_text").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(core::Error{
        core::Location{marker.string(), 0, 0, {}}, "resume.json is damaged",
        fmt::format(
            "the JSON that rocklab calibrate wrote, with \"config\" and \"config_text\" ({})",
            e.what())});
  }
  if (!fs::exists(f.config) || core::ReadInputFile(f.config, "config file") != f.config_text) {
    throw core::InputError(
        core::Error{core::Location{f.config.string(), 0, 0, "--resume"},
                    "the calibration config is gone or changed since the calibration started",
                    "the config as it was (its text is in resume.json)"});
  }
  return f;
}

void WriteHistory(const fs::path& path, const calibrate::SearchResult& r,
                  const std::vector<calibrate::Parameter>& parameters,
                  const std::vector<calibrate::Target>& targets) {
  const std::size_t n = r.evaluations.size();
  std::vector<std::string> names = {"evaluation", "stage_0design_1surrogate_2local_3global", "ok"};
  for (const auto& p : parameters) names.push_back(p.Label());
  for (const auto& t : targets) {
    names.push_back(t.name + "_mean");
    names.push_back(t.name + "_spread");
  }
  for (const char* s : {"objective", "objective_scatter", "wall_time_s"}) names.emplace_back(s);
  std::vector<std::vector<double>> col(names.size(), std::vector<double>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const calibrate::Evaluation& e = r.evaluations[k];
    std::vector<double> v = {static_cast<double>(e.index),
                             static_cast<double>(calibrate::StageCode(e.stage)), e.ok ? 1.0 : 0.0};
    for (const double x : e.values) v.push_back(x);
    for (std::size_t t = 0; t < targets.size(); ++t) {
      v.push_back(e.mean[t]);
      v.push_back(e.spread[t]);
    }
    v.push_back(e.objective);
    v.push_back(e.scatter);
    v.push_back(e.wall_time);
    for (std::size_t c = 0; c < names.size(); ++c) col[c][k] = v[c];
  }
  std::vector<core::CsvOutColumn> columns;
  for (std::size_t c = 0; c < names.size(); ++c) columns.push_back({names[c], col[c]});
  core::WriteCsv(path, columns);
}

void WritePlots(const fs::path& dir, const calibrate::SearchResult& r,
                const std::vector<calibrate::Target>& targets) {
  core::LinePlot objective;
  objective.title = "calibration objective";
  objective.x_label = "evaluation";
  objective.y_label = "J (sum of squared normalised misfits)";
  objective.log_y = true;
  core::PlotSeries each, best;
  each.label = "each evaluation";
  each.style = core::SeriesStyle::kPoints;
  best.label = "best so far";
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& e : r.evaluations) {
    if (!e.ok) continue;
    each.x.push_back(static_cast<double>(e.index));
    each.y.push_back(std::max(e.objective, 1e-12));
    lowest = std::min(lowest, e.objective);
    best.x.push_back(static_cast<double>(e.index));
    best.y.push_back(std::max(lowest, 1e-12));
  }
  objective.series = {each, best};
  core::WriteLinePlot(objective, dir / "objective.png");
  // Each target: achieved over measured, with the measurement's and the model's bands.
  core::LinePlot achieved;
  achieved.title = "targets: achieved (best point) against measured";
  achieved.x_label = "target";
  achieved.y_label = "value / measured";
  core::PlotSeries measured, sim, hi, lo;
  measured.label = "measured +- uncertainty";
  measured.style = core::SeriesStyle::kLinesPoints;
  sim.label = "achieved (mean of the realisations)";
  sim.style = core::SeriesStyle::kPoints;
  const calibrate::Evaluation& b = r.evaluations[r.best];
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const double x = static_cast<double>(t + 1), v = targets[t].value;
    measured.x.insert(measured.x.end(), {x, x, std::nan("")});
    measured.y.insert(measured.y.end(), {1 - targets[t].uncertainty / v,
                                         1 + targets[t].uncertainty / v, std::nan("")});
    sim.x.push_back(x);
    sim.y.push_back(b.mean[t] / v);
  }
  achieved.series = {measured, sim};
  achieved.x_range = std::pair{0.5, static_cast<double>(targets.size()) + 0.5};
  core::WriteLinePlot(achieved, dir / "targets.png");
}

// Each DEM run in a child rocklab (this executable's `calibrate-worker`), unless the config
// keeps them in this process.
calibrate::DemRunOptions RunOptionsOf(const calibrate::CalibrationConfig& config, bool allow_long) {
  calibrate::DemRunOptions o;
  o.allow_long = allow_long;
  o.time_limit = config.calibration.run_time_limit;
  if (config.calibration.isolate_runs)
    o.worker = {fs::read_symlink("/proc/self/exe").string(), "calibrate-worker"};
  return o;
}

void RunCalibration(const Folder& folder, const AppContext& context, bool resumed,
                    const calibrate::Dispatch& dispatch) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto doc = core::ConfigDocument::Parse(folder.config_text, folder.config.string(),
                                               folder.config.parent_path());
  const auto config = core::ParseConfig<calibrate::CalibrationConfig>(doc);
  const std::vector<calibrate::Parameter> parameters = calibrate::ParametersOf(config);
  const std::vector<calibrate::Target> targets = calibrate::TargetsOf(config);
  calibrate::DemSimulator simulator(targets, parameters, RunOptionsOf(config, context.allow_long));
  calibrate::SearchOptions o;
  o.dispatch = dispatch;
  o.strategy = config.calibration.strategy;
  o.budget = config.calibration.budget;
  o.time_budget = config.calibration.time_budget;
  o.design_points = config.calibration.design_points;
  o.threads = config.calibration.threads;
  o.realisations = config.calibration.realisations;
  o.seed = config.calibration.seed;
  o.stop_within_uncertainty = config.calibration.stop_within_uncertainty;
  const calibrate::Journal journal(folder.dir / "journal.jsonl");
  auto progress = context.MakeProgress();
  const calibrate::SearchResult r =
      calibrate::Search(parameters, targets, simulator, o, &journal, *progress);
  if (!context.quiet) {
    for (const std::string& note : r.notes) std::cerr << "rocklab: note: " << note << '\n';
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const calibrate::Evaluation& best = r.evaluations[r.best];
  // best.toml: the first target's scene with the calibrated values; other scenes beside it.
  const calibrate::Overrides values = calibrate::SceneValues(parameters, best.values);
  std::vector<fs::path> scenes;
  for (const auto& t : targets) {
    if (std::find(scenes.begin(), scenes.end(), t.scene) == scenes.end()) scenes.push_back(t.scene);
  }
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    const std::string name =
        s == 0 ? "best.toml" : fmt::format("best_{}.toml", scenes[s].stem().string());
    core::WriteFileAtomic(
        folder.dir / name,
        fmt::format("# {} with the calibrated values of {} (rocklab calibrate)\n{}",
                    scenes[s].string(), folder.config.string(),
                    calibrate::CalibratedScene(scenes[s], values)));
  }
  WriteHistory(folder.dir / "history.csv", r, parameters, targets);
  calibrate::WriteHistoryH5(folder.dir / "history.h5", r.evaluations, parameters, targets);
  WritePlots(folder.dir, r, targets);
  nlohmann::json best_parameters = nlohmann::json::object(), achieved = nlohmann::json::array();
  nlohmann::json scene_values = nlohmann::json::object();
  for (const auto& [key, value] : values) scene_values[key] = value;
  nlohmann::json intervals = nlohmann::json::object(), sensitivities = nlohmann::json::object();
  const auto finite = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    best_parameters[parameters[k].Label()] = best.values[k];
    if (r.uncertainty) {
      intervals[parameters[k].Label()] = {{"sd", finite(r.uncertainty->sd[k])},
                                          {"low", finite(r.uncertainty->low[k])},
                                          {"high", finite(r.uncertainty->high[k])}};
    }
  }
  if (r.uncertainty) {
    for (std::size_t t = 0; t < targets.size(); ++t) {
      nlohmann::json row = nlohmann::json::object();
      for (std::size_t k = 0; k < parameters.size(); ++k)
        row[parameters[k].Label()] = finite(r.uncertainty->sensitivity[t][k]);
      sensitivities[targets[t].name] = row;
    }
  }
  for (std::size_t t = 0; t < targets.size(); ++t) {
    achieved.push_back(
        {{"name", targets[t].name},
         {"scene", targets[t].scene.string()},
         {"field", targets[t].field},
         {"measured", targets[t].value},
         {"uncertainty", targets[t].uncertainty},
         {"achieved", best.mean[t]},
         {"achieved_spread", best.spread[t]},
         {"normalised_misfit", (best.mean[t] - targets[t].value) / targets[t].uncertainty}});
  }
  std::size_t failed = 0;
  for (const auto& e : r.evaluations) failed += e.ok ? 0 : 1;
  nlohmann::json failures = nlohmann::json::array();
  for (const auto& e : r.evaluations) {
    if (!e.ok) failures.push_back({{"evaluation", e.index}, {"reason", e.failure}});
  }
  const nlohmann::json results = {{"best_parameters", best_parameters},
                                  {"best_scene_values", scene_values},
                                  {"best_evaluation", r.best},
                                  {"confidence_intervals_95", intervals},
                                  {"sensitivities_dln_target_dln_parameter", sensitivities},
                                  {"objective", best.objective},
                                  {"objective_scatter", best.scatter},
                                  {"targets", achieved},
                                  {"evaluations", r.evaluations.size()},
                                  {"failed_evaluations", failures},
                                  {"dem_runs", (r.evaluations.size() - r.reused) * scenes.size() *
                                                   static_cast<std::size_t>(o.realisations)},
                                  {"reused_from_journal", r.reused},
                                  {"journal_notes", r.notes},
                                  {"resumed", resumed},
                                  {"stopped_by", r.stopped_by},
                                  {"wall_time_s", wall}};
  nlohmann::json summary = {
      {"command", "calibrate"}, {"results", results}, {"config", core::ConfigToJson(config)}};
  core::WriteFileAtomic(folder.dir / "summary.json", summary.dump(2) + "\n");
  if (!context.quiet) {
    std::cout << fmt::format(
        "{} evaluations ({} from the journal, {} failed), stopped by {}: J = {:.4g} (scatter "
        "{:.2g})\n",
        r.evaluations.size(), r.reused, failed, r.stopped_by, best.objective, best.scatter);
    for (std::size_t k = 0; k < parameters.size(); ++k)
      std::cout << fmt::format("  {} = {:.6g}\n", parameters[k].Label(), best.values[k]);
    for (const auto& a : achieved) {
      std::cout << fmt::format("  {}: {:.5g} against {:.5g} +- {:.3g}\n",
                               a["name"].get<std::string>(), a["achieved"].get<double>(),
                               a["measured"].get<double>(), a["uncertainty"].get<double>());
    }
    std::cout << "results in " << folder.dir.string() << '\n';
  }
}

}  // namespace

void RegisterCalibrate(CLI::App& app, AppContext& context) {
  struct Args {
    std::string config, out, resume;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Tune DEM scene keys until the simulated readings match measured ones");
  cmd->fallthrough();
  cmd->add_option("config", args->config, "calibration config (TOML)");
  cmd->add_option("--out", args->out,
                  "calibration folder (its journal checkpoints every evaluation)");
  cmd->add_option("--resume", args->resume,
                  "continue the calibration in this folder after a crash or a kill");
  cmd->callback([args, &context] {
    if (!args->resume.empty() && (!args->config.empty() || !args->out.empty())) {
      throw core::InputError(core::Error{core::Location{"--resume", 0, 0, {}},
                                         "--resume takes the folder alone",
                                         "rocklab calibrate --resume DIR"});
    }
    if (args->resume.empty() && (args->config.empty() || args->out.empty())) {
      throw core::InputError(core::Error{core::Location{"calibrate", 0, 0, {}},
                                         "a config and --out are needed",
                                         "rocklab calibrate CONFIG --out DIR, or --resume DIR"});
    }
    calibrate::Dispatch dispatch;
#ifdef ROCKLAB_WITH_MPI
    std::unique_ptr<calibrate::MpiSession> mpi;
    if (calibrate::MpiSession::Launched()) {
      mpi = std::make_unique<calibrate::MpiSession>();
      if (mpi->size() > 1 && mpi->rank() > 0) {
        // A worker: the same problem, its evaluations from rank 0.
        const Folder f = args->resume.empty()
                             ? Folder{fs::path(args->out), fs::absolute(args->config),
                                      core::ReadInputFile(args->config, "config file")}
                             : Resume(args->resume);
        const auto config = core::ParseConfig<calibrate::CalibrationConfig>(
            core::ConfigDocument::Parse(f.config_text, f.config.string(), f.config.parent_path()));
        const auto parameters = calibrate::ParametersOf(config);
        const auto targets = calibrate::TargetsOf(config);
        calibrate::DemSimulator simulator(targets, parameters,
                                          RunOptionsOf(config, context.allow_long));
        mpi->Serve(simulator, parameters, targets, config.calibration.realisations,
                   config.calibration.seed);
        return;
      }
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
    const std::string& dir = args->resume.empty() ? args->out : args->resume;
    if (dir.empty())
      throw core::InputError(
          core::Error{core::Location{{}, 0, 0, "--out"}, "--out is empty", "a folder name"});
    if (!args->resume.empty()) {
      const core::FileLock lock = core::LockFolder(dir);
      RunCalibration(Resume(args->resume), context, true, dispatch);
      return;
    }
    // The config, its targets and its scenes are read before the folder is made, so that a bad
    // one leaves nothing.
    const auto config =
        core::ParseConfig<calibrate::CalibrationConfig>(core::ConfigDocument::Load(args->config));
    calibrate::DemRunOptions checks;
    checks.allow_long = context.allow_long;
    calibrate::DemSimulator check(calibrate::TargetsOf(config), calibrate::ParametersOf(config),
                                  checks);
    try {
      calibrate::CheckBudget(config.calibration, check, context.allow_long);
    } catch (const core::InputError& e) {
      throw core::LocatedIn(e, args->config);
    }
    const core::FileLock lock = core::LockFolder(dir);
    RunCalibration(Start(args->config, config, args->out, context.force), context, false, dispatch);
  });

  // Hidden: a worker process of a calibration's DEM runs (calibrate/dem_simulator.hpp). Its
  // replies go to the stdout it was started with; anything else written to stdout goes to stderr.
  // It ends at the end of its input, which is also when the calibration that started it ends.
  CLI::App* worker = app.add_subcommand(
      "calibrate-worker", "serves the DEM runs of rocklab calibrate on stdin and stdout");
  worker->group("");
  worker->callback([] {
    const int replies = ::dup(STDOUT_FILENO);
    ::dup2(STDERR_FILENO, STDOUT_FILENO);
    calibrate::ServeDemRuns(std::cin, [replies](const std::string& line) {
      for (std::size_t sent = 0; sent < line.size();) {
        const ssize_t n = ::write(replies, line.data() + sent, line.size() - sent);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw core::RuntimeFailure("the calibration that started this worker has gone");
        sent += static_cast<std::size_t>(n);
      }
    });
  });
}

}  // namespace rocklab::apps
