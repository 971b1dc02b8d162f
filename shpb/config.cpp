#include "shpb/config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rocklab::shpb {

double BarOptions::WaveSpeed() const {
  return wave_speed.value_or(std::sqrt(youngs_modulus / density));
}

double BarOptions::Area() const { return 0.25 * std::numbers::pi * diameter * diameter; }

BarOptions BarOptions::Incident() const {
  BarOptions b = *this;
  b.transmitted.reset();
  return b;
}

BarOptions BarOptions::Transmitted() const {
  BarOptions b = Incident();
  if (!transmitted) return b;
  const BarOverride& o = *transmitted;
  if (o.youngs_modulus || o.density) b.wave_speed.reset();
  b.youngs_modulus = o.youngs_modulus.value_or(b.youngs_modulus);
  b.density = o.density.value_or(b.density);
  b.diameter = o.diameter.value_or(b.diameter);
  b.poisson_ratio = o.poisson_ratio.value_or(b.poisson_ratio);
  if (o.wave_speed) b.wave_speed = o.wave_speed;
  return b;
}

void BarOverride::Describe(core::Schema<BarOverride>& s) {
  s.Field("youngs_modulus", &BarOverride::youngs_modulus, "Young's modulus of the transmitted bar")
      .Unit("Pa")
      .Above(0);
  s.Field("density", &BarOverride::density, "density of the transmitted bar")
      .Unit("kg/m^3")
      .Above(0);
  s.Field("diameter", &BarOverride::diameter, "diameter of the transmitted bar").Unit("m").Above(0);
  s.Field("poisson_ratio", &BarOverride::poisson_ratio, "Poisson's ratio of the transmitted bar")
      .Min(0.05)
      .Below(0.5);
  s.Field("wave_speed", &BarOverride::wave_speed,
          "wave speed of the transmitted bar; sqrt(E/rho) when unset and its E or density is set")
      .Unit("m/s")
      .Above(0);
}

void BarOptions::Describe(core::Schema<BarOptions>& s) {
  s.Field("youngs_modulus", &BarOptions::youngs_modulus, "Young's modulus of the bars")
      .Unit("Pa")
      .Required()
      .Above(0);
  s.Field("density", &BarOptions::density, "density of the bars")
      .Unit("kg/m^3")
      .Required()
      .Above(0);
  s.Field("diameter", &BarOptions::diameter, "bar diameter").Unit("m").Required().Above(0);
  DescribeBeyondMaterial(s);
}

void GaugeOptions::Describe(core::Schema<GaugeOptions>& s) {
  s.Field("incident_distance", &GaugeOptions::incident_distance,
          "incident gauge to the specimen face")
      .Unit("m")
      .Required()
      .Above(0);
  s.Field("transmitted_distance", &GaugeOptions::transmitted_distance,
          "specimen face to the transmitted gauge")
      .Unit("m")
      .Required()
      .Above(0);
}

double SpecimenOptions::GaugeLength() const {
  return kind == SpecimenKind::kCylinder ? length.value_or(0.0) : diameter;
}

double SpecimenOptions::StressPerForce() const {
  if (kind == SpecimenKind::kCylinder) return 1.0 / (0.25 * std::numbers::pi * diameter * diameter);
  return 2.0 / (std::numbers::pi * diameter * thickness.value_or(0.0));
}

double SpecimenOptions::Volume() const {
  const double face = 0.25 * std::numbers::pi * diameter * diameter;
  return kind == SpecimenKind::kCylinder ? face * length.value_or(0.0)
                                         : face * thickness.value_or(0.0);
}

void SpecimenOptions::Describe(core::Schema<SpecimenOptions>& s) {
  s.Field("kind", &SpecimenOptions::kind, "specimen: compression cylinder or Brazilian disc");
  s.Field("diameter", &SpecimenOptions::diameter, "specimen diameter")
      .Unit("m")
      .Required()
      .Above(0);
  s.Field("length", &SpecimenOptions::length, "cylinder length").Unit("m").Above(0);
  s.Field("thickness", &SpecimenOptions::thickness, "disc thickness").Unit("m").Above(0);
}

void SpecimenOptions::Validate(core::TableChecker& check) const {
  if (kind == SpecimenKind::kCylinder) {
    if (!length)
      check.Fail("length", "missing key '" + check.Dotted("length") + "'",
                 "a cylinder needs its length (m)");
    if (thickness)
      check.Fail("thickness", check.Dotted("thickness") + " is for discs",
                 "remove it, or set kind = \"disc\"");
  } else {
    if (!thickness)
      check.Fail("thickness", "missing key '" + check.Dotted("thickness") + "'",
                 "a disc needs its thickness (m)");
    if (length)
      check.Fail("length", check.Dotted("length") + " is for cylinders",
                 "remove it, or set kind = \"cylinder\"");
  }
}

GaugeChain SignalOptions::IncidentChain(double poisson_ratio) const {
  return GaugeChain{bridge,         gauge_factor,    excitation_voltage,
                    amplifier_gain, strain_per_volt, poisson_ratio};
}

GaugeChain SignalOptions::TransmittedChain(double poisson_ratio) const {
  GaugeChain c = IncidentChain(poisson_ratio);
  if (transmitted_gauge_factor) c.gauge_factor = *transmitted_gauge_factor;
  if (transmitted_excitation_voltage) c.excitation_voltage = *transmitted_excitation_voltage;
  if (transmitted_amplifier_gain) c.amplifier_gain = *transmitted_amplifier_gain;
  return c;
}

GaugeChain SignalOptions::ChainOf(const GaugeChannelOptions& g, double poisson_ratio) const {
  GaugeChain c =
      g.bar == BarSide::kIncident ? IncidentChain(poisson_ratio) : TransmittedChain(poisson_ratio);
  if (g.gauge_factor) c.gauge_factor = *g.gauge_factor;
  if (g.excitation_voltage) c.excitation_voltage = *g.excitation_voltage;
  if (g.amplifier_gain) c.amplifier_gain = *g.amplifier_gain;
  if (g.strain_per_volt) c.strain_per_volt = *g.strain_per_volt;
  return c;
}

void GaugeChannelOptions::Describe(core::Schema<GaugeChannelOptions>& s) {
  s.Field("bar", &GaugeChannelOptions::bar, "the bar the gauge is on").Required();
  s.Field("column", &GaugeChannelOptions::column,
          "its column in the signal file (a scope channel: CH1, C2, Channel A)")
      .Required();
  s.Field("file", &GaugeChannelOptions::file,
          "its own file, when not signals.file (a one-channel scope file: its channel whatever the "
          "column)");
  s.Field("gauge_factor", &GaugeChannelOptions::gauge_factor,
          "its gauge factor, when it differs from the bar's")
      .Above(0);
  s.Field("excitation_voltage", &GaugeChannelOptions::excitation_voltage,
          "its bridge excitation, when it differs")
      .Unit("V")
      .Above(0);
  s.Field("amplifier_gain", &GaugeChannelOptions::amplifier_gain,
          "its amplifier gain, when it differs")
      .Above(0);
  s.Field("strain_per_volt", &GaugeChannelOptions::strain_per_volt,
          "its calibration factor, bridge = \"calibrated\"")
      .Unit("1/V")
      .Above(0);
  s.Field("clip_level", &GaugeChannelOptions::clip_level,
          "its recorder limit (file units), when it differs from signals.clip_level")
      .Above(0);
  s.Field("use", &GaugeChannelOptions::use,
          "false: read and reported but left out of the bar's average (a gauge that came loose)");
}

void SignalOptions::Describe(core::Schema<SignalOptions>& s) {
  s.Field("file", &SignalOptions::file,
          "signal file, relative to the config (required by reduce unless every channel has its "
          "own): a CSV table, a LANL .raw or a scope export");
  s.Field("format", &SignalOptions::format,
          "what the signal files are; auto: .raw LANL, .isf Tektronix, .trc LeCroy, .csv by its "
          "first lines (PicoScope, Tektronix or a plain table)");
  s.Field("incident_file", &SignalOptions::incident_file,
          "the incident channel's own file (a scope's one-channel export)");
  s.Field("transmitted_file", &SignalOptions::transmitted_file,
          "the transmitted channel's own file");
  s.Field("time_column", &SignalOptions::time_column, "time column");
  s.Field("incident_column", &SignalOptions::incident_column, "incident-bar gauge column");
  s.Field("transmitted_column", &SignalOptions::transmitted_column, "transmitted-bar gauge column");
  s.Field("units", &SignalOptions::units, "what the gauge columns hold");
  s.Field("bridge", &SignalOptions::bridge, "bridge of the gauges, for volts");
  s.Field("gauge_factor", &SignalOptions::gauge_factor, "gauge factor").Above(0);
  s.Field("excitation_voltage", &SignalOptions::excitation_voltage, "bridge excitation")
      .Unit("V")
      .Min(0);
  s.Field("amplifier_gain", &SignalOptions::amplifier_gain, "amplifier gain").Above(0);
  s.Field("strain_per_volt", &SignalOptions::strain_per_volt,
          "calibration factor, bridge = \"calibrated\"")
      .Unit("1/V")
      .Min(0);
  s.Field("transmitted_gauge_factor", &SignalOptions::transmitted_gauge_factor,
          "gauge factor of the transmitted channel, when it differs")
      .Above(0);
  s.Field("transmitted_excitation_voltage", &SignalOptions::transmitted_excitation_voltage,
          "excitation of the transmitted channel, when it differs")
      .Unit("V")
      .Above(0);
  s.Field("transmitted_amplifier_gain", &SignalOptions::transmitted_amplifier_gain,
          "gain of the transmitted channel, when it differs")
      .Above(0);
  s.Field("compression_positive", &SignalOptions::compression_positive,
          "true when compression is positive in the file");
  s.Field("clip_level", &SignalOptions::clip_level,
          "recorder limit (file units); samples at or beyond it are clipped")
      .Above(0);
  s.Field("time_scale", &SignalOptions::time_scale, "factor from the time column to seconds")
      .Above(0);
  s.TableArray("gauge", &SignalOptions::gauge,
               "several gauges a bar, each checked for clipping and averaged (instead of "
               "incident_column and transmitted_column)");
}

void SignalOptions::Validate(core::TableChecker& check) const {
  if (!gauge.empty()) {
    if (incident_column != "incident" || transmitted_column != "transmitted") {
      check.Fail("gauge", "both [[signals.gauge]] and incident_column / transmitted_column",
                 "the columns in [[signals.gauge]] alone");
    }
    if (incident_file || transmitted_file) {
      check.Fail("gauge", "both [[signals.gauge]] and incident_file / transmitted_file",
                 "each gauge's own file in [[signals.gauge]]");
    }
    for (const BarSide bar : {BarSide::kIncident, BarSide::kTransmitted}) {
      const bool any = std::any_of(gauge.begin(), gauge.end(), [&](const GaugeChannelOptions& g) {
        return g.bar == bar && g.use;
      });
      if (!any) {
        check.Fail(
            "gauge",
            fmt::format("no [[signals.gauge]] in use on the {} bar", core::EnumToString(bar)),
            "at least one gauge a bar with use = true");
      }
    }
    for (std::size_t k = 0; k < gauge.size(); ++k) {
      for (std::size_t q = 0; q < k; ++q) {
        if (gauge[q].column == gauge[k].column) {
          check.Fail("gauge",
                     fmt::format("the column '{}' is named by two gauges", gauge[k].column),
                     "one column a gauge");
        }
      }
    }
  }
  if (!Volts()) return;
  if (bridge == Bridge::kCalibrated) {
    if (!(strain_per_volt > 0)) {
      check.Fail("strain_per_volt", "missing key '" + check.Dotted("strain_per_volt") + "'",
                 "bridge = \"calibrated\" needs the strain per volt (1/V)");
    }
  } else if (!(excitation_voltage > 0)) {
    check.Fail("excitation_voltage", "missing key '" + check.Dotted("excitation_voltage") + "'",
               "volts through a bridge need its excitation voltage (V)");
  }
}

void CrackOptions::Describe(core::Schema<CrackOptions>& s) {
  s.Field("time", &CrackOptions::time, "time of the first visible crack, recorder clock")
      .Unit("s")
      .Required();
}

void WindowOptions::Describe(core::Schema<WindowOptions>& s) {
  s.Field("incident", &WindowOptions::incident, "incident pulse [start, end] at its gauge")
      .Unit("s");
  s.Field("reflected_start", &WindowOptions::reflected_start,
          "reflected pulse start at the incident gauge")
      .Unit("s");
  s.Field("transmitted_start", &WindowOptions::transmitted_start,
          "transmitted pulse start at its gauge")
      .Unit("s");
}

void AnalysisOptions::Describe(core::Schema<AnalysisOptions>& s) {
  s.Field("dispersion_correction", &AnalysisOptions::dispersion_correction,
          "Pochhammer-Chree phase correction from gauges to faces");
  s.Field("amplitude_correction", &AnalysisOptions::amplitude_correction,
          "with the phase correction, the first mode's amplitude factors (Tyas & Pope): the force "
          "of a surface strain is E A M1 M2 x it, held at 1.25 above where it reaches it");
  s.Field("stress", &AnalysisOptions::stress,
          "stress from the back (1-wave), front (2-wave) or mean (3-wave) force");
  s.Field("strain_rate", &AnalysisOptions::strain_rate,
          "strain rate from the reflected wave (1-wave), the incident and transmitted (2-wave) or "
          "all three (3-wave)");
  s.Field("alignment", &AnalysisOptions::alignment,
          "place the reflected and transmitted windows by the bars' travel times (geometry), by "
          "each pulse's onset (its rising edge extrapolated to zero) or by its foot (where it "
          "leaves the noise) relative to the incident pulse's");
  s.Field("threshold_fraction", &AnalysisOptions::threshold_fraction,
          "pulse detection level, fraction of the peak")
      .Above(0)
      .Below(1);
  s.Field("plateau_fraction", &AnalysisOptions::plateau_fraction,
          "strain-rate plateau level, fraction of the maximum")
      .Above(0)
      .Below(1);
  s.Field(
       "equilibrium_tolerance", &AnalysisOptions::equilibrium_tolerance,
       "|F1/F2 - 1| allowed over the loading branch (stress above half its peak) before a warning")
      .Above(0);
  s.Field("gauge_spread_tolerance", &AnalysisOptions::gauge_spread_tolerance,
          "RMS difference between the gauges of one bar over the pulse, as a fraction of its peak, "
          "allowed before a warning")
      .Above(0);
  s.Field("baseline_duration", &AnalysisOptions::baseline_duration,
          "pre-trigger time for the baseline; 0: automatic")
      .Unit("s")
      .Min(0);
}

void ShpbConfig::Describe(core::Schema<ShpbConfig>& s) {
  s.Table("bars", &ShpbConfig::bars, "incident and transmitted bars", true);
  s.Table("gauges", &ShpbConfig::gauges, "gauge positions", true);
  s.Table("specimen", &ShpbConfig::specimen, "specimen geometry", true);
  s.Table("signals", &ShpbConfig::signals, "the recorded gauge signals", true);
  s.Table("crack", &ShpbConfig::crack, "crack time from DIC, for the crack-damage stress");
  s.Table("windows", &ShpbConfig::windows, "pulse windows that override detection");
  s.Table("analysis", &ShpbConfig::analysis, "analysis choices");
}

std::vector<std::filesystem::path> ShpbConfig::Inputs() const {
  std::vector<std::filesystem::path> out;
  const auto add = [&](const std::optional<std::filesystem::path>& f) {
    const std::filesystem::path p = f.value_or(signals.file);
    if (!p.empty() && std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  };
  if (signals.gauge.empty()) {
    add(signals.incident_file);
    add(signals.transmitted_file);
  }
  for (const GaugeChannelOptions& g : signals.gauge) add(g.file);
  return out;
}

void ShpbConfig::Validate(core::TableChecker& check) const {
  if (analysis.amplitude_correction && !analysis.dispersion_correction) {
    check.Fail(
        "analysis", "analysis.amplitude_correction without analysis.dispersion_correction",
        "dispersion_correction = true (the amplitude factors belong to the dispersive mode)");
  }
  const bool own_files =
      signals.gauge.empty()
          ? signals.incident_file && signals.transmitted_file
          : std::all_of(signals.gauge.begin(), signals.gauge.end(),
                        [](const GaugeChannelOptions& g) { return g.file.has_value(); });
  if (signals.file.empty() && !own_files) {
    check.Fail("signals", "missing required key 'signals.file'",
               "expected path (the signal CSV or .raw file)");
  }
}

}  // namespace rocklab::shpb
