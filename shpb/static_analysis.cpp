#include "shpb/static_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "rock/uct_curve.hpp"

namespace rocklab::shpb {

void StaticSpecimen::Describe(core::Schema<StaticSpecimen>& s) {
  s.Field("diameter", &StaticSpecimen::diameter, "specimen diameter").Unit("m").Required().Above(0);
  s.Field("length", &StaticSpecimen::length, "cylinder length (uct)").Unit("m").Above(0);
  s.Field("thickness", &StaticSpecimen::thickness, "disc thickness (bdt)").Unit("m").Above(0);
}

void StaticData::Describe(core::Schema<StaticData>& s) {
  s.Field("file", &StaticData::file, "load and gauge CSV, relative to the config").Required();
  s.Field("force_column", &StaticData::force_column, "load column");
  s.Field("force_scale", &StaticData::force_scale, "newtons per file unit (1000 for kN)").Above(0);
  s.Field("axial_strain_column", &StaticData::axial_strain_column, "uct: axial gauge column");
  s.Field("lateral_strain_column", &StaticData::lateral_strain_column,
          "uct: lateral (hoop) gauge column");
  s.Field("strain_column", &StaticData::strain_column,
          "bdt: centre gauge along the unloaded diameter");
  s.Field("strain_scale", &StaticData::strain_scale, "strain per file unit (1e-6 for microstrain)")
      .Above(0);
  s.Field("compression_positive", &StaticData::compression_positive,
          "true when compressive load and strain are positive");
}

void StaticAnalysis::Describe(core::Schema<StaticAnalysis>& s) {
  s.Field("linear_range", &StaticAnalysis::linear_range,
          "stress range (fractions of the peak) of the average modulus and nu")
      .Min(0)
      .Max(1);
  s.Field("tangent_width", &StaticAnalysis::tangent_width,
          "width (fraction of the peak) of the tangent fit at 50 %")
      .Above(0)
      .Max(0.5);
}

void StaticAnalysis::Validate(core::TableChecker& check) const {
  if (!(linear_range[1] > linear_range[0])) {
    check.Fail("linear_range",
               fmt::format("{} = [{}, {}]", check.Dotted("linear_range"), linear_range[0],
                           linear_range[1]),
               "an increasing pair of fractions of the peak");
  }
}

void CompressiveProperties::Describe(core::Schema<CompressiveProperties>& s) {
  s.Field("youngs_modulus", &CompressiveProperties::youngs_modulus,
          "compressive Young's modulus E_c")
      .Unit("Pa")
      .Required()
      .Above(0);
  s.Field("poisson_ratio", &CompressiveProperties::poisson_ratio,
          "compressive Poisson's ratio nu_c")
      .Required()
      .Above(0)
      .Below(0.5);
}

void StaticConfig::Describe(core::Schema<StaticConfig>& s) {
  s.Table("specimen", &StaticConfig::specimen, "specimen geometry", true);
  s.Table("data", &StaticConfig::data, "the recorded load and strains", true);
  s.Table("analysis", &StaticConfig::analysis, "analysis ranges");
  s.Field("gauge_half_length", &StaticConfig::gauge_half_length,
          "bdt: half-length L of the centre gauge")
      .Unit("m")
      .Min(0);
  s.Table("compression", &StaticConfig::compression,
          "bdt: E_c and nu_c from a UCT, for A* and nu_t");
}

void StaticConfig::Validate(core::TableChecker& check) const {
  // The centre gauge lies along a diameter of the disc: its half-length is at most the radius.
  if (gauge_half_length > 0.5 * specimen.diameter) {
    check.Fail("gauge_half_length",
               fmt::format("gauge_half_length = {} m on a disc of diameter {} m: the gauge would "
                           "reach past the disc's edge",
                           gauge_half_length, specimen.diameter),
               fmt::format("at most the radius, {} m", 0.5 * specimen.diameter));
  }
}

double AStar(double d, double l, double nu) {
  return (1.0 - nu) * (1.0 - d / l * std::atan(2.0 * l / d)) +
         2.0 * d * d * (1.0 + nu) / (d * d + 4.0 * l * l);
}

UctResult AnalyseUct(const std::vector<double>& force, const std::vector<double>& axial,
                     const std::vector<double>& lateral, double area, const StaticAnalysis& a) {
  std::vector<double> stress(force.size());
  for (std::size_t i = 0; i < force.size(); ++i) stress[i] = force[i] / area;
  return rock::AnalyseUctCurve(std::move(stress), axial, lateral,
                               rock::CurveWindows{a.linear_range, a.tangent_width});
}

BdtResult AnalyseBdt(const std::vector<double>& force, const std::vector<double>& strain,
                     double diameter, double thickness, double half_length,
                     const std::optional<CompressiveProperties>& c, const StaticAnalysis& a) {
  BdtResult r;
  const std::size_t n = force.size();
  r.stress.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    r.stress[i] = 2.0 * force[i] / (std::numbers::pi * diameter * thickness);
  r.strain = strain;
  const std::size_t ip = rock::LoadingPeak(r.stress, "bdt");
  r.tensile_strength = r.stress[ip];
  const double llo = a.linear_range[0] * r.tensile_strength,
               lhi = a.linear_range[1] * r.tensile_strength;
  const rock::WindowFit fit = rock::WindowSlope(strain, r.stress, r.stress, ip, llo, lhi);
  rock::RequireWindowPoints(fit, "the indirect tensile modulus", llo, lhi);
  r.indirect_modulus = fit.slope;
  if (c && half_length > 0) {
    r.a_star = AStar(diameter, half_length, c->poisson_ratio);
    r.tensile_modulus = r.indirect_modulus * r.a_star;
    r.tensile_poisson_ratio = *r.tensile_modulus * c->poisson_ratio / c->youngs_modulus;
  } else {
    r.notes.push_back("no [compression] properties or gauge_half_length: E_t and nu_t need both");
  }
  return r;
}

namespace {

core::CsvTable ReadData(const StaticConfig& config) { return core::ReadCsv(config.data.file); }

std::vector<double> Scaled(const std::vector<double>& v, double k) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] * k;
  return out;
}

[[noreturn]] void Missing(const char* key, const char* expected) {
  throw core::InputError(
      core::Error{core::Location{{}, 0, 0, key}, fmt::format("missing key '{}'", key), expected});
}

}  // namespace

UctResult AnalyseUct(const StaticConfig& config) {
  if (!config.specimen.length) Missing("specimen.length", "the cylinder length (m)");
  const core::CsvTable table = ReadData(config);
  const double sign = config.data.compression_positive ? 1.0 : -1.0;
  const double area = 0.25 * std::numbers::pi * config.specimen.diameter * config.specimen.diameter;
  return AnalyseUct(
      Scaled(table.Column(config.data.force_column), sign * config.data.force_scale),
      Scaled(table.Column(config.data.axial_strain_column), sign * config.data.strain_scale),
      Scaled(table.Column(config.data.lateral_strain_column), sign * config.data.strain_scale),
      area, config.analysis);
}

BdtResult AnalyseBdt(const StaticConfig& config) {
  if (!config.specimen.thickness) Missing("specimen.thickness", "the disc thickness (m)");
  const core::CsvTable table = ReadData(config);
  const double sign = config.data.compression_positive ? 1.0 : -1.0;
  // The centre gauge stretches: tensile strain positive, so compression-positive files flip it.
  return AnalyseBdt(
      Scaled(table.Column(config.data.force_column), sign * config.data.force_scale),
      Scaled(table.Column(config.data.strain_column), -sign * config.data.strain_scale),
      config.specimen.diameter, *config.specimen.thickness, config.gauge_half_length,
      config.compression, config.analysis);
}

}  // namespace rocklab::shpb
