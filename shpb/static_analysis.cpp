#include "shpb/static_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/csv.hpp"
#include "core/error.hpp"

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
  s.Field("lateral_strain_column", &StaticData::lateral_strain_column, "uct: lateral (hoop) gauge column");
  s.Field("strain_column", &StaticData::strain_column, "bdt: centre gauge along the unloaded diameter");
  s.Field("strain_scale", &StaticData::strain_scale, "strain per file unit (1e-6 for microstrain)").Above(0);
  s.Field("compression_positive", &StaticData::compression_positive, "true when compressive load and strain are positive");
}

void StaticAnalysis::Describe(core::Schema<StaticAnalysis>& s) {
  s.Field("linear_range", &StaticAnalysis::linear_range, "stress range (fractions of the peak) of the average modulus and nu")
      .Min(0).Max(1);
  s.Field("tangent_width", &StaticAnalysis::tangent_width, "width (fraction of the peak) of the tangent fit at 50 %")
      .Above(0).Max(0.5);
}

void StaticAnalysis::Validate(core::TableChecker& check) const {
  if (!(linear_range[1] > linear_range[0])) {
    check.Fail("linear_range", fmt::format("{} = [{}, {}]", check.Dotted("linear_range"), linear_range[0], linear_range[1]),
               "an increasing pair of fractions of the peak");
  }
}

void CompressiveProperties::Describe(core::Schema<CompressiveProperties>& s) {
  s.Field("youngs_modulus", &CompressiveProperties::youngs_modulus, "compressive Young's modulus E_c").Unit("Pa").Required().Above(0);
  s.Field("poisson_ratio", &CompressiveProperties::poisson_ratio, "compressive Poisson's ratio nu_c").Required().Above(0).Below(0.5);
}

void StaticConfig::Describe(core::Schema<StaticConfig>& s) {
  s.Table("specimen", &StaticConfig::specimen, "specimen geometry", true);
  s.Table("data", &StaticConfig::data, "the recorded load and strains", true);
  s.Table("analysis", &StaticConfig::analysis, "analysis ranges");
  s.Field("gauge_half_length", &StaticConfig::gauge_half_length, "bdt: half-length L of the centre gauge").Unit("m").Min(0);
  s.Table("compression", &StaticConfig::compression, "bdt: E_c and nu_c from a UCT, for A* and nu_t");
}

double AStar(double d, double l, double nu) {
  return (1.0 - nu) * (1.0 - d / l * std::atan(2.0 * l / d)) + 2.0 * d * d * (1.0 + nu) / (d * d + 4.0 * l * l);
}

namespace {

struct Fit {
  double slope = 0.0;
  std::size_t points = 0;
};

// Least-squares slope of y on x over the loading-branch samples whose stress lies in [lo, hi].
Fit Slope(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& stress,
          std::size_t last, double lo, double hi) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i <= last; ++i) {
    if (stress[i] < lo || stress[i] > hi) continue;
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
    ++n;
  }
  Fit f;
  f.points = n;
  const double dn = static_cast<double>(n);
  const double den = dn * sxx - sx * sx;
  if (n >= 2 && den != 0) f.slope = (dn * sxy - sx * sy) / den;
  return f;
}

// Centred running mean of v[0..last] over 2 half + 1 samples (shorter at the ends).
std::vector<double> RunningMean(const std::vector<double>& v, std::size_t last, std::size_t half) {
  std::vector<double> out(last + 1);
  for (std::size_t i = 0; i <= last; ++i) {
    const std::size_t a = i > half ? i - half : 0;
    const std::size_t b = std::min(last, i + half);
    double sum = 0;
    for (std::size_t k = a; k <= b; ++k) sum += v[k];
    out[i] = sum / static_cast<double>(b - a + 1);
  }
  return out;
}

void NeedPoints(const Fit& f, const char* what, double lo, double hi) {
  if (f.points < 3) {
    throw core::InputError(core::Error{core::Location{}, fmt::format("only {} samples between {:.4g} and {:.4g} MPa for {}",
                                                                     f.points, lo * 1e-6, hi * 1e-6, what),
                                       "a denser record on the loading branch, or a wider analysis range"});
  }
}

std::size_t PeakIndex(const std::vector<double>& stress) {
  return static_cast<std::size_t>(std::max_element(stress.begin(), stress.end()) - stress.begin());
}

void CheckRecord(std::size_t n, std::size_t ip, const char* test) {
  if (n < 10) {
    throw core::InputError(core::Error{core::Location{}, fmt::format("{} record of {} samples", test, n), "at least 10 samples"});
  }
  if (ip < 5) {
    throw core::InputError(core::Error{core::Location{}, fmt::format("the {} load peaks at sample {}", test, ip),
                                       "a loading branch (check data.compression_positive and the columns)"});
  }
}

}  // namespace

UctResult AnalyseUct(const std::vector<double>& force, const std::vector<double>& axial,
                     const std::vector<double>& lateral, double area, const StaticAnalysis& a) {
  UctResult r;
  const std::size_t n = force.size();
  r.stress.resize(n);
  for (std::size_t i = 0; i < n; ++i) r.stress[i] = force[i] / area;
  r.axial_strain = axial;
  r.lateral_strain = lateral;
  const std::size_t ip = PeakIndex(r.stress);
  CheckRecord(n, ip, "uct");
  r.peak_stress = r.stress[ip];
  r.strain_at_peak = axial[ip];
  const double p = r.peak_stress;

  const double tlo = (0.5 - 0.5 * a.tangent_width) * p, thi = (0.5 + 0.5 * a.tangent_width) * p;
  const Fit tangent = Slope(axial, r.stress, r.stress, ip, tlo, thi);
  NeedPoints(tangent, "the tangent modulus", tlo, thi);
  r.tangent_modulus = tangent.slope;
  // Secant to the first crossing of 50 % of the peak.
  std::size_t k = 1;
  while (k < ip && r.stress[k] < 0.5 * p) ++k;
  const double f = (0.5 * p - r.stress[k - 1]) / (r.stress[k] - r.stress[k - 1]);
  const double e50 = axial[k - 1] + f * (axial[k] - axial[k - 1]);
  r.secant_modulus = 0.5 * p / e50;
  const double llo = a.linear_range[0] * p, lhi = a.linear_range[1] * p;
  const Fit average = Slope(axial, r.stress, r.stress, ip, llo, lhi);
  NeedPoints(average, "the average modulus", llo, lhi);
  r.average_modulus = average.slope;
  r.poisson_ratio = -Slope(axial, lateral, r.stress, ip, llo, lhi).slope;

  r.volumetric_strain.resize(n);
  r.crack_volumetric_strain.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    r.volumetric_strain[i] = axial[i] + 2.0 * lateral[i];
    r.crack_volumetric_strain[i] = r.volumetric_strain[i] - (1.0 - 2.0 * r.poisson_ratio) * r.stress[i] / r.average_modulus;
  }
  // Gauge noise moves a maximum and a threshold crossing: both are found on running means over
  // the samples within 1 % of the peak stress on either side.
  std::size_t half = 0;
  while (half < ip / 4 && r.stress[ip / 2 + half] - r.stress[ip / 2] < 0.01 * p) ++half;
  const std::vector<double> ev = RunningMean(r.volumetric_strain, ip, half);
  const std::vector<double> ecv = RunningMean(r.crack_volumetric_strain, ip, half);
  // Crack damage: the volumetric strain's reversal on the loading branch.
  const auto iv = static_cast<std::size_t>(std::max_element(ev.begin(), ev.end()) - ev.begin());
  if (iv < ip) {
    r.crack_damage_stress = r.stress[iv];
  } else {
    r.notes.push_back("the volumetric strain does not reverse before the peak: no crack-damage stress");
  }
  // Crack initiation: where eps_cv leaves its linear-range level (by 3 x its scatter there, at
  // least 2e-7) for the last time before the crack damage.
  double mean = 0, count = 0;
  for (std::size_t i = 0; i <= ip; ++i) {
    if (r.stress[i] >= llo && r.stress[i] <= lhi) {
      mean += ecv[i];
      count += 1;
    }
  }
  mean /= count;
  double var = 0;
  for (std::size_t i = 0; i <= ip; ++i) {
    if (r.stress[i] >= llo && r.stress[i] <= lhi) var += std::pow(ecv[i] - mean, 2);
  }
  const double tol = std::max(3.0 * std::sqrt(var / count), 2e-7);
  const std::size_t limit = r.crack_damage_stress ? iv : ip;
  std::optional<std::size_t> ci;
  for (std::size_t i = limit + 1; i-- > 0;) {
    if (r.stress[i] < lhi) break;
    if (ecv[i] >= mean - tol) {
      ci = i;
      break;
    }
  }
  if (!ci) {
    // Dilatancy began inside the linear range: scan from its start instead.
    for (std::size_t i = 0; i <= limit; ++i) {
      if (r.stress[i] >= llo && ecv[i] < mean - tol) {
        ci = i;
        break;
      }
    }
    r.notes.push_back("crack volumetric strain departs inside analysis.linear_range: narrow it for a better E and nu");
  }
  if (ci && *ci < limit) r.crack_initiation_stress = r.stress[*ci];
  return r;
}

BdtResult AnalyseBdt(const std::vector<double>& force, const std::vector<double>& strain, double diameter,
                     double thickness, double half_length, const std::optional<CompressiveProperties>& c,
                     const StaticAnalysis& a) {
  BdtResult r;
  const std::size_t n = force.size();
  r.stress.resize(n);
  for (std::size_t i = 0; i < n; ++i) r.stress[i] = 2.0 * force[i] / (std::numbers::pi * diameter * thickness);
  r.strain = strain;
  const std::size_t ip = PeakIndex(r.stress);
  CheckRecord(n, ip, "bdt");
  r.tensile_strength = r.stress[ip];
  const double llo = a.linear_range[0] * r.tensile_strength, lhi = a.linear_range[1] * r.tensile_strength;
  const Fit fit = Slope(strain, r.stress, r.stress, ip, llo, lhi);
  NeedPoints(fit, "the indirect tensile modulus", llo, lhi);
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
  throw core::InputError(core::Error{core::Location{{}, 0, 0, key}, fmt::format("missing key '{}'", key), expected});
}

}  // namespace

UctResult AnalyseUct(const StaticConfig& config) {
  if (!config.specimen.length) Missing("specimen.length", "the cylinder length (m)");
  const core::CsvTable table = ReadData(config);
  const double sign = config.data.compression_positive ? 1.0 : -1.0;
  const double area = 0.25 * std::numbers::pi * config.specimen.diameter * config.specimen.diameter;
  return AnalyseUct(Scaled(table.Column(config.data.force_column), sign * config.data.force_scale),
                    Scaled(table.Column(config.data.axial_strain_column), sign * config.data.strain_scale),
                    Scaled(table.Column(config.data.lateral_strain_column), sign * config.data.strain_scale), area,
                    config.analysis);
}

BdtResult AnalyseBdt(const StaticConfig& config) {
  if (!config.specimen.thickness) Missing("specimen.thickness", "the disc thickness (m)");
  const core::CsvTable table = ReadData(config);
  const double sign = config.data.compression_positive ? 1.0 : -1.0;
  // The centre gauge stretches: tensile strain positive, so compression-positive files flip it.
  return AnalyseBdt(Scaled(table.Column(config.data.force_column), sign * config.data.force_scale),
                    Scaled(table.Column(config.data.strain_column), -sign * config.data.strain_scale),
                    config.specimen.diameter, *config.specimen.thickness, config.gauge_half_length, config.compression,
                    config.analysis);
}

}  // namespace rocklab::shpb
