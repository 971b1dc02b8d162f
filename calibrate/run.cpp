#include "calibrate/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "calibrate/history.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/file_lock.hpp"
#include "core/input_file.hpp"
#include "core/output_folder.hpp"
#include "core/plot.hpp"

namespace rocklab::calibrate {

namespace fs = std::filesystem;

namespace {

void WriteHistory(const fs::path& path, const SearchResult& r,
                  const std::vector<Parameter>& parameters, const std::vector<Target>& targets) {
  const std::size_t n = r.evaluations.size();
  std::vector<std::string> names = {"evaluation", "stage", "ok"};
  std::vector<std::string> stages(n);  // design, surrogate, local or global
  for (const auto& p : parameters) names.push_back(p.Label());
  for (const auto& t : targets) {
    names.push_back(t.name + "_mean");
    names.push_back(t.name + "_spread");
  }
  for (const char* s : {"objective", "objective_scatter", "wall_time_s"}) names.emplace_back(s);
  std::vector<std::vector<double>> col(names.size(), std::vector<double>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const Evaluation& e = r.evaluations[k];
    stages[k] = core::EnumToString(e.stage);
    std::vector<double> v = {static_cast<double>(e.index), 0.0, e.ok ? 1.0 : 0.0};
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
  for (std::size_t c = 0; c < names.size(); ++c) {
    columns.push_back(c == 1 ? core::CsvOutColumn{names[c], {}, stages}
                             : core::CsvOutColumn{names[c], col[c]});
  }
  core::WriteCsv(path, columns);
}

void WritePlots(const fs::path& dir, const SearchResult& r, const std::vector<Target>& targets) {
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
  const Evaluation& b = r.evaluations[r.best];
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

// best.toml: the first target's scene with the calibrated values; other scenes beside it.
// Returns the scenes.
std::vector<fs::path> WriteBestScenes(const CalibrationFolder& folder,
                                      const std::vector<Target>& targets, const Overrides& values) {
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
                    CalibratedScene(scenes[s], values)));
  }
  return scenes;
}

nlohmann::json Finite(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// The best point's parameters with their 95 % intervals, and the sensitivities of the targets,
// added to the summary's results `out`.
void BestParameters(const SearchResult& r, const std::vector<Parameter>& parameters,
                    const std::vector<Target>& targets, nlohmann::json& out) {
  const Evaluation& best = r.evaluations[r.best];
  nlohmann::json best_parameters = nlohmann::json::object();
  nlohmann::json intervals = nlohmann::json::object(), sensitivities = nlohmann::json::object();
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    best_parameters[parameters[k].Label()] = best.values[k];
    if (r.uncertainty) {
      intervals[parameters[k].Label()] = {{"sd", Finite(r.uncertainty->sd[k])},
                                          {"low", Finite(r.uncertainty->low[k])},
                                          {"high", Finite(r.uncertainty->high[k])}};
    }
  }
  if (r.uncertainty) {
    for (std::size_t t = 0; t < targets.size(); ++t) {
      nlohmann::json row = nlohmann::json::object();
      for (std::size_t k = 0; k < parameters.size(); ++k)
        row[parameters[k].Label()] = Finite(r.uncertainty->sensitivity[t][k]);
      sensitivities[targets[t].name] = row;
    }
  }
  out["best_parameters"] = best_parameters;
  out["confidence_intervals_95"] = intervals;
  out["sensitivities_dln_target_dln_parameter"] = sensitivities;
}

// Each target: measured, achieved at the best point and the normalised misfit.
nlohmann::json Achieved(const Evaluation& best, const std::vector<Target>& targets) {
  nlohmann::json achieved = nlohmann::json::array();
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
  return achieved;
}

SearchOptions SearchOptionsOf(const CalibrationConfig& config, const Dispatch& dispatch) {
  SearchOptions o;
  o.dispatch = dispatch;
  o.strategy = config.calibration.strategy;
  o.budget = config.calibration.budget;
  o.time_budget = config.calibration.time_budget;
  o.design_points = config.calibration.design_points;
  o.threads = config.calibration.threads;
  o.realisations = config.calibration.realisations;
  o.seed = config.calibration.seed;
  o.stop_within_uncertainty = config.calibration.stop_within_uncertainty;
  return o;
}

}  // namespace

CalibrationFolder CalibrationFolder::Start(const std::string& config,
                                           const CalibrationConfig& parsed, const std::string& out,
                                           bool force) {
  CalibrationFolder f{fs::path(out), fs::absolute(config),
                      core::ReadInputFile(config, "config file")};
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

CalibrationFolder CalibrationFolder::Resume(const std::string& dir) {
  const fs::path marker = fs::path(dir) / "resume.json";
  if (!fs::exists(marker)) {
    throw core::InputError(core::Error{core::Location{dir, 0, 0, "--resume"},
                                       "not a calibration folder (no resume.json)",
                                       "the --out folder of an interrupted `rocklab calibrate`"});
  }
  const std::string text = core::ReadInputFile(marker, "resume marker");
  CalibrationFolder f{fs::path(dir), {}, {}};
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

CalibrationConfig CalibrationFolder::Parse() const {
  return core::ParseConfig<CalibrationConfig>(
      core::ConfigDocument::Parse(config_text, config.string(), config.parent_path()));
}

DemRunOptions RunOptionsOf(const CalibrationConfig& config, bool allow_long,
                           const std::vector<std::string>& worker) {
  DemRunOptions o;
  o.allow_long = allow_long;
  o.time_limit = config.calibration.run_time_limit;
  if (!config.calibration.isolate_runs) return o;
  o.worker = worker;
  if (o.worker.empty())
    o.worker = {fs::read_symlink("/proc/self/exe").string(), "calibrate-worker"};
  return o;
}

void CheckBeforeStart(const CalibrationConfig& config, const std::string& config_path,
                      bool allow_long) {
  DemRunOptions checks;
  checks.allow_long = allow_long;
  const DemSimulator check(TargetsOf(config), ParametersOf(config), checks);
  try {
    CheckBudget(config.calibration, check, allow_long);
  } catch (const core::InputError& e) {
    throw core::LocatedIn(e, config_path);
  }
}

CalibrationOutcome CalibrateAndWrite(const CalibrationFolder& folder,
                                     const CalibrationSettings& settings,
                                     core::Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const CalibrationConfig config = folder.Parse();
  CalibrationOutcome out{{}, ParametersOf(config), TargetsOf(config), {}, 0};
  DemSimulator simulator(out.targets, out.parameters,
                         RunOptionsOf(config, settings.allow_long, settings.worker));
  const SearchOptions o = SearchOptionsOf(config, settings.dispatch);
  const Journal journal(folder.dir / "journal.jsonl");
  out.search = Search(out.parameters, out.targets, simulator, o, &journal, progress);
  const SearchResult& r = out.search;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Evaluation& best = r.evaluations[r.best];
  const Overrides values = SceneValues(out.parameters, best.values);
  const std::vector<fs::path> scenes = WriteBestScenes(folder, out.targets, values);
  WriteHistory(folder.dir / "history.csv", r, out.parameters, out.targets);
  WriteHistoryH5(folder.dir / "history.h5", r.evaluations, out.parameters, out.targets);
  WritePlots(folder.dir, r, out.targets);
  nlohmann::json scene_values = nlohmann::json::object();
  for (const auto& [key, value] : values) scene_values[key] = value;
  nlohmann::json failures = nlohmann::json::array();
  for (const auto& e : r.evaluations) {
    if (e.ok) continue;
    ++out.failed;
    failures.push_back({{"evaluation", e.index}, {"reason", e.failure}});
  }
  out.results = {{"best_scene_values", scene_values},
                 {"best_evaluation", r.best},
                 {"objective", best.objective},
                 {"objective_scatter", best.scatter},
                 {"targets", Achieved(best, out.targets)},
                 {"evaluations", r.evaluations.size()},
                 {"failed_evaluations", failures},
                 {"dem_runs", (r.evaluations.size() - r.reused) * scenes.size() *
                                  static_cast<std::size_t>(o.realisations)},
                 {"reused_from_journal", r.reused},
                 {"journal_notes", r.notes},
                 {"resumed", settings.resumed},
                 {"stopped_by", r.stopped_by},
                 {"wall_time_s", wall}};
  BestParameters(r, out.parameters, out.targets, out.results);
  const nlohmann::json summary = {
      {"command", "calibrate"}, {"results", out.results}, {"config", core::ConfigToJson(config)}};
  core::WriteFileAtomic(folder.dir / "summary.json", summary.dump(2) + "\n");
  return out;
}

CalibrationOutcome StartCalibration(const std::string& config, const std::string& out, bool force,
                                    const CalibrationSettings& settings, core::Progress& progress) {
  if (out.empty())
    throw core::InputError(
        core::Error{core::Location{{}, 0, 0, "--out"}, "--out is empty", "a folder name"});
  const auto parsed = core::ParseConfig<CalibrationConfig>(core::ConfigDocument::Load(config));
  CheckBeforeStart(parsed, config, settings.allow_long);
  const core::FileLock lock = core::LockFolder(out);
  return CalibrateAndWrite(CalibrationFolder::Start(config, parsed, out, force), settings,
                           progress);
}

CalibrationOutcome ResumeCalibration(const std::string& dir, const CalibrationSettings& settings,
                                     core::Progress& progress) {
  const core::FileLock lock = core::LockFolder(dir);
  CalibrationSettings resumed = settings;
  resumed.resumed = true;
  return CalibrateAndWrite(CalibrationFolder::Resume(dir), resumed, progress);
}

}  // namespace rocklab::calibrate
