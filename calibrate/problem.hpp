// The calibration problem: parameters mapped to the unit cube, targets, the objective, the
// simulator interface the DEM is reached through, the space-filling design and the journal that
// checkpoints every evaluation.
//
// Objective: J = sum_t w_t ((s_t - v_t) / u_t)^2, s_t the mean of target t over the R
// realisations (the same seeds for every parameter vector: common random numbers, so that J's
// differences between parameter vectors are not seed noise), v_t the measured value, u_t its
// uncertainty. Its scatter, what seed noise leaves in J, is estimated from the realisations'
// spread: e_t = sd_t / sqrt(R) the standard error of s_t, dJ ~ sqrt(sum_t (2 w_t r_t e_t / u_t)^2)
// + sum_t w_t (e_t / u_t)^2 with r_t = (s_t - v_t) / u_t.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "calibrate/config.hpp"
#include "calibrate/overrides.hpp"
#include "core/enum_names.hpp"
#include "core/rng.hpp"

namespace rocklab::calibrate {

struct Parameter {
  std::string key;
  double min = 0, max = 1;
  Scaling scaling = Scaling::kLinear;
  std::string relative_to =
      {};  // empty, or an earlier parameter's key: the value is a multiple of it
  std::vector<std::string> scales = {};  // names of the targets proportional to the value
  Overrides ties = {};              // keys set to ratio x this parameter's scene value ([[tie]])
  double FromUnit(double u) const;  // u in [0, 1] to the value
  double ToUnit(double value) const;
  std::string Label() const;  // the key, or "key/relative_to" for a ratio
};

struct Target {
  std::string name, field;
  std::filesystem::path scene;
  double value = 0, uncertainty = 1, weight = 1;
};

// The problem of a config (its paths resolved against the config's folder when it was read);
// targets read from summary files are resolved (InputError when the file or its field is missing).
std::vector<Parameter> ParametersOf(const CalibrationConfig& c);
std::vector<Target> TargetsOf(const CalibrationConfig& c);

// The scene keys' values for the searched `values`: a parameter relative to another is its value
// times the other's scene value; each of a parameter's ties follows its scene value.
Overrides SceneValues(const std::vector<Parameter>& parameters, const std::vector<double>& values);

// Runs `realisations` seeds (seed, seed + 1, ...) of every target's scene with the parameter values
// set, and returns per target the realisations' values (NaN where a run gave no reading). Throws
// what the run throws (a failed run).
class Simulator {
 public:
  virtual ~Simulator() = default;
  virtual std::vector<std::vector<double>> Run(const Overrides& values, int realisations,
                                               std::uint64_t seed) = 0;
};

// The search stage that asked for an evaluation: the space-filling design, the surrogate's
// trust region, a local search (BOBYQA), a global one (CRS2), or an evaluated point moved along
// its proportional parameters (Parameter::scales).
enum class Stage : std::uint8_t { kDesign, kSurrogate, kLocal, kGlobal, kScaled };

struct Evaluation {
  std::size_t index = 0;  // in the order the strategy asked for it
  Stage stage = Stage::kDesign;
  std::vector<double> unit;    // the point in [0, 1]^n
  std::vector<double> values;  // the parameter values
  bool ok = false;
  std::string failure;
  std::vector<double> mean,
      spread;  // per target: mean and standard deviation over the realisations
  double objective = 0, scatter = 0;
  double wall_time = 0;  // s
};

nlohmann::json ToJson(const Evaluation& e);
Evaluation EvaluationFromJson(const nlohmann::json& j);

// J and its scatter for the means and spreads of R realisations.
void Score(const std::vector<Target>& targets, int realisations, Evaluation& e);

// `points` points of a Latin hypercube in [0, 1]^dims: the best (largest smallest distance) of 32
// random hypercubes from `rng`.
std::vector<std::vector<double>> LatinHypercube(int points, int dims, core::Rng rng);

// Every finished evaluation, one JSON line each, appended and flushed as it finishes, so that a
// killed calibration loses nothing it finished; Load reads them back for a resume.
class Journal {
 public:
  explicit Journal(std::filesystem::path path) : path_(std::move(path)) {}
  void Append(const Evaluation& e) const;
  // The records, in file order; empty when there is no journal. A last line torn by a kill is
  // cut off the file (so the next Append starts a line of its own), and a line in the middle that
  // is no record is skipped: each is said in `notes`, and never costs the records after it.
  std::vector<Evaluation> Load(std::vector<std::string>* notes = nullptr) const;
  const std::filesystem::path& path() const { return path_; }

 private:
  void RepairTail(std::size_t offset, bool whole) const;
  std::filesystem::path path_;
};

}  // namespace rocklab::calibrate

template <>
struct rocklab::core::EnumNames<rocklab::calibrate::Stage> {
  static constexpr std::array<std::pair<rocklab::calibrate::Stage, std::string_view>, 5> kValues{
      {{rocklab::calibrate::Stage::kDesign, "design"},
       {rocklab::calibrate::Stage::kSurrogate, "surrogate"},
       {rocklab::calibrate::Stage::kLocal, "local"},
       {rocklab::calibrate::Stage::kGlobal, "global"},
       {rocklab::calibrate::Stage::kScaled, "scaled"}}};
};
