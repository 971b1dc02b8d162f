#include "shpb/static_synth.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/rng.hpp"

namespace rocklab::shpb {

void StaticSynthConfig::Describe(core::Schema<StaticSynthConfig>& s) {
  s.Field("seed", &StaticSynthConfig::seed, "random seed (gauge noise)");
  s.Field("kind", &StaticSynthConfig::kind, "test");
  s.Table("specimen", &StaticSynthConfig::specimen, "specimen geometry", true);
  s.Field("youngs_modulus", &StaticSynthConfig::youngs_modulus, "E (uct) or E_t (bdt)")
      .Unit("Pa")
      .Above(0);
  s.Field("poisson_ratio", &StaticSynthConfig::poisson_ratio, "nu (uct)").Above(0).Below(0.5);
  s.Field("peak_stress", &StaticSynthConfig::peak_stress, "UCS (uct) or tensile strength (bdt)")
      .Unit("Pa")
      .Above(0);
  s.Field("crack_initiation_stress", &StaticSynthConfig::crack_initiation_stress, "uct: CI")
      .Unit("Pa")
      .Above(0);
  s.Field("crack_damage_stress", &StaticSynthConfig::crack_damage_stress, "uct: CD")
      .Unit("Pa")
      .Above(0);
  s.Field("toe_strain", &StaticSynthConfig::toe_strain, "uct: crack-closure strain").Min(0);
  s.Field("toe_stress", &StaticSynthConfig::toe_stress, "uct: crack-closure stress scale")
      .Unit("Pa")
      .Above(0);
  s.Field("gauge_half_length", &StaticSynthConfig::gauge_half_length,
          "bdt: centre gauge half-length L")
      .Unit("m")
      .Above(0);
  s.Table("compression", &StaticSynthConfig::compression, "bdt: E_c and nu_c");
  s.Field("samples", &StaticSynthConfig::samples, "samples on the loading branch").Min(20);
  s.Field("noise", &StaticSynthConfig::noise, "gauge noise, standard deviation").Min(0);
}

void StaticSynthConfig::Validate(core::TableChecker& check) const {
  if (kind == StaticKind::kUct &&
      !(crack_initiation_stress < crack_damage_stress && crack_damage_stress < peak_stress)) {
    check.Fail("crack_damage_stress",
               "crack_initiation_stress < crack_damage_stress < peak_stress does not hold",
               "CI < CD < UCS");
  }
  if (kind == StaticKind::kBdt && !compression)
    check.Fail("compression", "missing table [compression]", "E_c and nu_c of the rock");
  if (kind == StaticKind::kUct && !specimen.length)
    check.Fail("specimen", "missing key 'specimen.length'", "the cylinder length (m)");
  if (kind == StaticKind::kBdt && !specimen.thickness)
    check.Fail("specimen", "missing key 'specimen.thickness'", "the disc thickness (m)");
}

StaticRecord MakeStaticRecord(const StaticSynthConfig& c) {
  StaticRecord r;
  core::Rng root(c.seed);
  core::Rng na = root.Stream("noise", 0);
  core::Rng nb = root.Stream("noise", 1);
  const auto noise = [&](core::Rng& g) { return c.noise > 0 ? c.noise * g.Normal() : 0.0; };
  const double d = c.specimen.diameter;
  if (c.kind == StaticKind::kUct) {
    const double area = 0.25 * std::numbers::pi * d * d;
    const double a = (1 - 2 * c.poisson_ratio) /
                     (4 * c.youngs_modulus * (c.crack_damage_stress - c.crack_initiation_stress));
    const auto axial = [&](double s) {
      return s / c.youngs_modulus + c.toe_strain * (1 - std::exp(-s / c.toe_stress));
    };
    const auto lateral = [&](double s) {
      const double over = std::max(0.0, s - c.crack_initiation_stress);
      return -c.poisson_ratio * s / c.youngs_modulus - a * over * over;
    };
    for (int i = 0; i <= c.samples; ++i) {
      const double s = c.peak_stress * i / c.samples;
      r.force.push_back(s * area);
      r.strain_a.push_back(axial(s) + noise(na));
      r.strain_b.push_back(lateral(s) + noise(nb));
    }
    // After the peak the load falls by 20 % while the specimen keeps shortening and dilating.
    const double ea = axial(c.peak_stress), el = lateral(c.peak_stress);
    const int falling = c.samples / 20;  // samples after the peak
    for (int i = 1; i <= falling; ++i) {
      const double f = static_cast<double>(i) / static_cast<double>(falling);
      r.force.push_back(c.peak_stress * (1 - 0.2 * f) * area);
      r.strain_a.push_back(ea * (1 + 0.05 * f) + noise(na));
      r.strain_b.push_back(el * (1 + 0.5 * f) + noise(nb));
    }
  } else {
    const double t = *c.specimen.thickness;
    const double astar = AStar(d, c.gauge_half_length, c.compression->poisson_ratio);
    for (int i = 0; i <= c.samples; ++i) {
      const double st = c.peak_stress * i / c.samples;
      r.force.push_back(st * std::numbers::pi * d * t / 2);
      r.strain_a.push_back(st * astar / c.youngs_modulus + noise(na));
    }
    for (int i = 1; i <= c.samples / 20; ++i) {
      r.force.push_back(r.force[static_cast<std::size_t>(c.samples)] *
                        (1 - 0.5 * i / (c.samples / 20.0)));
      r.strain_a.push_back(r.strain_a.back() + 1e-6);
    }
  }
  return r;
}

StaticConfig StaticConfigOf(const StaticSynthConfig& c, const std::string& data_file) {
  StaticConfig r;
  r.specimen = c.specimen;
  r.data.file = data_file;
  if (c.kind == StaticKind::kUct) {
    r.specimen.thickness.reset();
    // The linear range ends below the crack initiation, as a user picks it from the plot.
    r.analysis.linear_range = {0.2,
                               std::min(0.6, 0.95 * c.crack_initiation_stress / c.peak_stress)};
  } else {
    r.specimen.length.reset();
    r.gauge_half_length = c.gauge_half_length;
    r.compression = c.compression;
  }
  return r;
}

std::string StaticConfigToml(const StaticSynthConfig& c, const std::string& data_file) {
  const StaticConfig config = StaticConfigOf(c, data_file);
  const std::string header = fmt::format("Analyse the {} record written by `rocklab synth static`.",
                                         core::EnumToString(c.kind));
  if (c.kind == StaticKind::kUct) {
    return core::ConfigToToml(
        config, header,
        {"data.force_column", "data.axial_strain_column", "data.lateral_strain_column"});
  }
  return core::ConfigToToml(config, header, {"data.force_column", "data.strain_column"});
}

}  // namespace rocklab::shpb
