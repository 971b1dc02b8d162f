#include "calibrate/config.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace rocklab::calibrate {

void ParameterOptions::Describe(core::Schema<ParameterOptions>& s) {
  s.Field("key", &ParameterOptions::key,
          "the scene-file key it sets, e.g. \"grains.cement_factor\"")
      .Required();
  s.Field("min", &ParameterOptions::min, "lower bound").Required();
  s.Field("max", &ParameterOptions::max, "upper bound").Required();
  s.Field("scaling", &ParameterOptions::scaling,
          "linear, or log (searched in ln value; bounds > 0)");
  s.Field("relative_to", &ParameterOptions::relative_to,
          "an earlier [[parameter]]'s key: this key is searched as a multiple of that one's value, "
          "min and max bounding the "
          "ratio (a ratio the physics sets, ks / kn or cohesion / tensile strength, as a parameter "
          "of its own)");
  s.Field("scales", &ParameterOptions::scales,
          "names of the [[target]]s proportional to this key's value, the keys relative to it "
          "following (the bond strengths for the peak stresses, the bond stiffness for the "
          "modulus): the staged search moves an evaluated point along it in closed form");
}

void TieOptions::Describe(core::Schema<TieOptions>& s) {
  s.Field("key", &TieOptions::key, "the scene-file key it sets, e.g. \"contact.normal_stiffness\"")
      .Required();
  s.Field("to", &TieOptions::to,
          "the [[parameter]] key it follows (its scene value, a multiple's included)")
      .Required();
  s.Field("ratio", &TieOptions::ratio, "key = ratio x that parameter's value").Required().Above(0);
}

void TargetOptions::Describe(core::Schema<TargetOptions>& s) {
  s.Field("name", &TargetOptions::name, "label in the tables (default: scene and field)");
  s.Field("scene", &TargetOptions::scene, "scene file simulated for this target").Required();
  s.Field("field", &TargetOptions::field, "summary field compared")
      .Required()
      .OneOf({"peak_stress_Pa", "crack_damage_stress_Pa", "crack_damage_over_peak",
              "youngs_modulus_Pa", "poisson_ratio", "peak_stress_std_Pa"});
  s.Field("value", &TargetOptions::value, "measured value (SI)");
  s.Field("summary", &TargetOptions::summary, "instead of value: a summary.json to read it from");
  s.Field("summary_field", &TargetOptions::summary_field,
          "the field read from `summary` (default: field)");
  s.Field("uncertainty", &TargetOptions::uncertainty,
          "one standard deviation of the measured value (SI)")
      .Required()
      .Above(0);
  s.Field("weight", &TargetOptions::weight, "weight of its squared normalised misfit").Above(0);
}

void CalibrationOptions::Describe(core::Schema<CalibrationOptions>& s) {
  s.Field("realisations", &CalibrationOptions::realisations,
          "seeds per evaluation (common random numbers)")
      .Min(1);
  s.Field("seed", &CalibrationOptions::seed,
          "seed of the design and first seed of the realisations");
  s.Field("budget", &CalibrationOptions::budget, "DEM evaluations at most").Min(1);
  s.Field("time_budget", &CalibrationOptions::time_budget, "wall time at most; 0: none")
      .Unit("s")
      .Min(0);
  s.Field("strategy", &CalibrationOptions::strategy,
          "staged: design, then BOBYQA from the best; bobyqa, crs2: plain NLopt");
  s.Field("design_points", &CalibrationOptions::design_points,
          "staged: space-filling points; 0: 2 n + 1")
      .Min(0);
  s.Field("threads", &CalibrationOptions::threads, "evaluations at a time; 0: one per core").Min(0);
  s.Field("run_time_limit", &CalibrationOptions::run_time_limit,
          "wall time a DEM run may take before it counts as failed; 0: none")
      .Unit("s")
      .Min(0);
  s.Field("stop_within_uncertainty", &CalibrationOptions::stop_within_uncertainty,
          "staged: stop once the best point has every target within its uncertainty (else only at "
          "J within its scatter)");
  s.Field("isolate_runs", &CalibrationOptions::isolate_runs,
          "each DEM run in a rocklab process of its own: a crash or a hang fails that evaluation, "
          "not the calibration");
}

void CalibrationConfig::Describe(core::Schema<CalibrationConfig>& s) {
  s.Table("calibration", &CalibrationConfig::calibration, "budget and strategy");
  s.TableArray("parameter", &CalibrationConfig::parameter, "the calibrated scene keys");
  s.TableArray("tie", &CalibrationConfig::tie,
               "scene keys held at a fixed multiple of a parameter, not searched");
  s.TableArray("target", &CalibrationConfig::target, "measured values to match");
}

std::string TargetOptions::Name() const {
  return name.empty() ? fmt::format("{}:{}", scene.stem().string(), field) : name;
}

// A `scales` names targets, each at most once over the parameters, on a parameter that is no
// multiple of another (moving it moves the keys relative to it).
void CalibrationConfig::CheckScales(core::TableChecker& check) const {
  std::vector<std::string> scaled;
  for (std::size_t k = 0; k < parameter.size(); ++k) {
    const ParameterOptions& p = parameter[k];
    if (!p.scales.empty() && !p.relative_to.empty()) {
      check.Fail(
          "parameter",
          fmt::format("parameter {} ({}): scales on a key relative to another", k + 1, p.key),
          "scales on the base key (its multiples follow it)");
    }
    for (const std::string& name : p.scales) {
      const bool known = std::any_of(target.begin(), target.end(),
                                     [&name](const TargetOptions& t) { return t.Name() == name; });
      if (!known) {
        check.Fail(
            "parameter",
            fmt::format("parameter {} ({}): scales names no target \"{}\"", k + 1, p.key, name),
            "the name of a [[target]]");
      }
      if (std::find(scaled.begin(), scaled.end(), name) != scaled.end()) {
        check.Fail("parameter", fmt::format("target \"{}\" is scaled by two parameters", name),
                   "each target in one parameter's scales at most");
      }
      scaled.push_back(name);
    }
  }
}

// A tie follows a parameter's key and sets a key that no parameter or other tie sets.
void CalibrationConfig::CheckTies(core::TableChecker& check) const {
  const auto parameter_key = [this](const std::string& key) {
    return std::any_of(parameter.begin(), parameter.end(),
                       [&key](const ParameterOptions& p) { return p.key == key; });
  };
  for (std::size_t k = 0; k < tie.size(); ++k) {
    const TieOptions& t = tie[k];
    if (!parameter_key(t.to)) {
      check.Fail("tie",
                 fmt::format("tie {} ({}): to = \"{}\" is no parameter's key", k + 1, t.key, t.to),
                 "the key of a [[parameter]]");
    }
    bool twice = parameter_key(t.key);
    for (std::size_t q = 0; q < k; ++q) twice = twice || tie[q].key == t.key;
    if (twice) {
      check.Fail("tie", fmt::format("tie {} ({}): the key is set twice", k + 1, t.key),
                 "a key no [[parameter]] or other [[tie]] sets");
    }
  }
}

void CalibrationConfig::Validate(core::TableChecker& check) const {
  if (parameter.empty())
    check.Fail("parameter", "no [[parameter]]", "at least one [[parameter]] with key, min, max");
  if (target.empty())
    check.Fail("target", "no [[target]]",
               "at least one [[target]] with scene, field, value, uncertainty");
  for (std::size_t k = 0; k < parameter.size(); ++k) {
    const ParameterOptions& p = parameter[k];
    if (!(p.max > p.min)) {
      check.Fail(
          "parameter",
          fmt::format("parameter {} ({}): min {} is not below max {}", k + 1, p.key, p.min, p.max),
          "min < max");
    }
    if (p.scaling == Scaling::kLog && !(p.min > 0)) {
      check.Fail("parameter",
                 fmt::format("parameter {} ({}): log scaling with min {}", k + 1, p.key, p.min),
                 "min > 0 for scaling = \"log\"");
    }
    bool earlier = false;
    for (std::size_t q = 0; q < k; ++q) {
      if (parameter[q].key == p.key)
        check.Fail("parameter", fmt::format("{} is calibrated twice", p.key), "each key once");
      earlier = earlier || parameter[q].key == p.relative_to;
    }
    if (!p.relative_to.empty() && !earlier) {
      check.Fail(
          "parameter",
          fmt::format("parameter {} ({}): relative_to = \"{}\" is no earlier parameter's key",
                      k + 1, p.key, p.relative_to),
          "the key of a [[parameter]] listed before this one");
    }
  }
  CheckScales(check);
  CheckTies(check);
  for (std::size_t k = 0; k < target.size(); ++k) {
    const TargetOptions& t = target[k];
    if (t.summary.empty() == !t.value.has_value()) {
      check.Fail("target",
                 fmt::format("target {} ({}): give one of value and summary", k + 1, t.field),
                 "value = ... or summary = \"...\", not both");
    }
  }
}

std::vector<std::filesystem::path> CalibrationConfig::Inputs() const {
  std::vector<std::filesystem::path> files;
  for (const TargetOptions& t : target) {
    files.push_back(t.scene);
    if (!t.summary.empty()) files.push_back(t.summary);
  }
  return files;
}

}  // namespace rocklab::calibrate
