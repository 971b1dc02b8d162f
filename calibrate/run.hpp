// A whole DEM calibration as `rocklab calibrate` runs it: its folder (started, or resumed after a
// crash or a kill), the search, and the files it leaves: best.toml (and best_<scene>.toml),
// history.csv, history.h5, objective.png, targets.png and summary.json.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "calibrate/config.hpp"
#include "calibrate/dem_simulator.hpp"
#include "calibrate/problem.hpp"
#include "calibrate/strategy.hpp"
#include "core/progress.hpp"

namespace rocklab::calibrate {

// The calibration folder: written in place (not staged), because its journal must outlive a
// kill; resume.json names the config and holds its text, so that a resume runs the same problem.
struct CalibrationFolder {
  std::filesystem::path dir, config;
  std::string config_text;

  // A new folder `out` for the config file `config` (parsed: its inputs must lie outside it);
  // an existing one is an InputError unless `force` replaces it.
  static CalibrationFolder Start(const std::string& config, const CalibrationConfig& parsed,
                                 const std::string& out, bool force);
  // The folder of an interrupted calibration; its config must be there and unchanged.
  static CalibrationFolder Resume(const std::string& dir);
  // The config as the folder holds it.
  CalibrationConfig Parse() const;
};

// Each DEM run in a worker process, unless the config keeps them in this process: `worker` is its
// command (empty: this executable's `calibrate-worker`; a Python caller names its interpreter).
DemRunOptions RunOptionsOf(const CalibrationConfig& config, bool allow_long,
                           const std::vector<std::string>& worker = {});

// The targets, their scenes and the budget checked before a folder is made, so that a bad config
// leaves nothing; errors name `config_path`.
void CheckBeforeStart(const CalibrationConfig& config, const std::string& config_path,
                      bool allow_long);

struct CalibrationSettings {
  bool allow_long = false;          // DEM runs past the step and CPU-time limits
  bool resumed = false;             // the folder is a resumed one (summary.json says so)
  Dispatch dispatch;                // empty: the config's threads here
  std::vector<std::string> worker;  // the DEM worker's command; empty: this executable's
};

struct CalibrationOutcome {
  SearchResult search;
  std::vector<Parameter> parameters;
  std::vector<Target> targets;
  nlohmann::json results;  // summary.json's "results"
  std::size_t failed = 0;  // evaluations that failed
};

// Runs the calibration of the folder's config and writes its files into the folder.
CalibrationOutcome CalibrateAndWrite(const CalibrationFolder& folder,
                                     const CalibrationSettings& settings, core::Progress& progress);

// `rocklab calibrate CONFIG --out DIR [--force]`: the config checked before the folder is made,
// then the calibration under the folder's lock (a second run on it is refused).
CalibrationOutcome StartCalibration(const std::string& config, const std::string& out, bool force,
                                    const CalibrationSettings& settings, core::Progress& progress);

// `rocklab calibrate --resume DIR`: the interrupted calibration of `dir`, under its lock.
CalibrationOutcome ResumeCalibration(const std::string& dir, const CalibrationSettings& settings,
                                     core::Progress& progress);

}  // namespace rocklab::calibrate
