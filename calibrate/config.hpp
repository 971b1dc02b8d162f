// The `rocklab calibrate` config: the parameters (any scene-file key, bounds, linear or log
// scaling), the targets (a measured value with its uncertainty, tied to a scene and a summary
// field) and the strategy.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/config.hpp"

namespace rocklab::calibrate {

enum class Scaling { kLinear, kLog };
enum class Strategy { kStaged, kBobyqa, kCrs2 };

struct ParameterOptions {
  std::string key;  // a scene-file key, e.g. "weibull.tensile_strength.scale"
  double min = 0.0, max = 0.0;
  Scaling scaling = Scaling::kLinear;
  std::string relative_to;  // an earlier parameter's key: searched as a multiple of its value
  std::vector<std::string> scales;  // names of the targets proportional to this key's value
  static void Describe(core::Schema<ParameterOptions>& s);
};

// A scene key held at a fixed multiple of a parameter's value, not searched: the contact
// stiffness kept in step with the bond stiffness, so that a move of the one scales every stiffness.
struct TieOptions {
  std::string key;     // the scene key it sets
  std::string to;      // the [[parameter]] key it follows
  double ratio = 0.0;  // key = ratio x that parameter's scene value
  static void Describe(core::Schema<TieOptions>& s);
};

struct TargetOptions {
  std::string name;             // for the tables; default: scene stem and field
  std::filesystem::path scene;  // the scene file the target is simulated with
  std::string field;            // peak_stress_Pa, crack_damage_stress_Pa, crack_damage_over_peak,
                                // youngs_modulus_Pa, poisson_ratio, peak_stress_std_Pa
  std::optional<double> value;  // measured; or read from `summary`
  std::filesystem::path
      summary;                // a summary.json of rocklab shpb / static / dem to read `value` from
  std::string summary_field;  // its results field (default: `field`)
  double uncertainty = 0.0;   // one standard deviation of the measurement, same unit
  double weight = 1.0;
  std::string Name() const;  // `name`, or "scene stem:field"
  static void Describe(core::Schema<TargetOptions>& s);
};

struct CalibrationOptions {
  int realisations = 3;      // seeds per evaluation (the same seeds for every parameter vector)
  std::uint64_t seed = 1;    // of the design and of the realisations: seed, seed + 1, ...
  int budget = 60;           // DEM evaluations at most
  double time_budget = 0.0;  // s of wall time at most; 0: none
  Strategy strategy = Strategy::kStaged;
  int design_points = 0;        // staged: space-filling points first; 0: 2 n + 1 for n parameters
  int threads = 0;              // evaluations at a time; 0: the machine's cores
  double run_time_limit = 0.0;  // s a DEM run may take before it counts as failed; 0: none
  bool stop_within_uncertainty =
      true;  // staged: stop once the best point has every target within its uncertainty
  bool isolate_runs =
      true;  // each DEM run in a child process, so that a crash fails one evaluation
  static void Describe(core::Schema<CalibrationOptions>& s);
};

struct CalibrationConfig {
  CalibrationOptions calibration;
  std::vector<ParameterOptions> parameter;
  std::vector<TieOptions> tie;
  std::vector<TargetOptions> target;
  static void Describe(core::Schema<CalibrationConfig>& s);
  void Validate(core::TableChecker& check) const;
  void CheckScales(core::TableChecker& check) const;
  void CheckTies(core::TableChecker& check) const;
  // The files a calibration reads besides its config: the targets' scenes and summaries.
  std::vector<std::filesystem::path> Inputs() const;
};

}  // namespace rocklab::calibrate

template <>
struct rocklab::core::EnumNames<rocklab::calibrate::Scaling> {
  static constexpr std::array<std::pair<rocklab::calibrate::Scaling, std::string_view>, 2> kValues{
      {{rocklab::calibrate::Scaling::kLinear, "linear"},
       {rocklab::calibrate::Scaling::kLog, "log"}}};
};

template <>
struct rocklab::core::EnumNames<rocklab::calibrate::Strategy> {
  static constexpr std::array<std::pair<rocklab::calibrate::Strategy, std::string_view>, 3> kValues{
      {{rocklab::calibrate::Strategy::kStaged, "staged"},
       {rocklab::calibrate::Strategy::kBobyqa, "bobyqa"},
       {rocklab::calibrate::Strategy::kCrs2, "crs2"}}};
};
