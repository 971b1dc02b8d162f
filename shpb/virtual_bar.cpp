#include "shpb/virtual_bar.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "shpb/bridge.hpp"
#include "shpb/dispersion.hpp"

namespace rocklab::shpb {

void VirtualGaugeOptions::Describe(core::Schema<VirtualGaugeOptions>& s) {
  s.Field("bar", &VirtualGaugeOptions::bar, "the bar the gauge is on").Required();
  s.Field("column", &VirtualGaugeOptions::column, "its column in signals.csv").Required();
  s.Field("sensitivity", &VirtualGaugeOptions::sensitivity,
          "what it reads of the bar's strain (a loose gauge: below 1)")
      .Above(0);
  s.Field(
      "bending", &VirtualGaugeOptions::bending,
      "bending strain over the axial one at the gauge, signed (opposite gauges: opposite signs)");
  s.Field("range", &VirtualGaugeOptions::range,
          "its recorder full scale in file units; 0: recorder.range")
      .Min(0);
  s.Field("delay", &VirtualGaugeOptions::delay, "its channel's lag behind the others")
      .Unit("s")
      .Min(0);
}

double MaterialOptions::Stress(double e) const {
  switch (law) {
    case MaterialLaw::kElastic:
      return youngs_modulus * e;
    case MaterialLaw::kElasticDamage: {
      // sigma = E e exp(-(e/e0)^m / m) peaks at e = e0 with sigma = E e0 exp(-1/m).
      const double e0 = peak_stress * std::exp(1.0 / damage_exponent) / youngs_modulus;
      if (e <= 0) return youngs_modulus * e;
      return youngs_modulus * e * std::exp(-std::pow(e / e0, damage_exponent) / damage_exponent);
    }
    case MaterialLaw::kBrittle: {
      const double ep = peak_stress / youngs_modulus;
      if (e <= ep) return youngs_modulus * e;
      return std::max(0.0, peak_stress * (1.0 - (e - ep) / softening_strain));
    }
  }
  return 0.0;
}

double MaterialOptions::MaxSlope() const {
  if (law == MaterialLaw::kBrittle) return std::max(youngs_modulus, peak_stress / softening_strain);
  return youngs_modulus;
}

void MaterialOptions::Describe(core::Schema<MaterialOptions>& s) {
  s.Field("law", &MaterialOptions::law, "specimen stress-strain law");
  s.Field("youngs_modulus", &MaterialOptions::youngs_modulus, "initial slope of the law")
      .Unit("Pa")
      .Above(0);
  s.Field("peak_stress", &MaterialOptions::peak_stress, "peak of elastic_damage and brittle laws")
      .Unit("Pa")
      .Above(0);
  s.Field("damage_exponent", &MaterialOptions::damage_exponent, "m of elastic_damage").Above(0);
  s.Field("softening_strain", &MaterialOptions::softening_strain,
          "brittle: strain from peak to zero stress")
      .Above(0);
}

void RecorderOptions::Describe(core::Schema<RecorderOptions>& s) {
  s.Field("sample_rate", &RecorderOptions::sample_rate, "sampling frequency").Unit("Hz").Above(0);
  s.Field("pre_trigger", &RecorderOptions::pre_trigger,
          "record time before the pulse reaches its gauge")
      .Unit("s")
      .Min(0);
  s.Field("duration", &RecorderOptions::duration, "record length").Unit("s").Above(0);
  s.Field("noise", &RecorderOptions::noise, "gauge noise, standard deviation in strain").Min(0);
  s.Field("bits", &RecorderOptions::bits, "quantisation bits over [-range, range]; 0: none")
      .Min(0)
      .Max(24);
  s.Field("range", &RecorderOptions::range, "recorder full scale in file units; 0: unlimited")
      .Min(0);
  s.Field("dispersion", &RecorderOptions::dispersion,
          "Pochhammer-Chree dispersion between faces and gauges");
  s.Field("mode_shape", &RecorderOptions::mode_shape,
          "with dispersion, the gauges read the first mode's surface strain (the section's force "
          "over E A M1 M2), not the section's mean");
  s.TableArray("gauge", &RecorderOptions::gauge,
               "several gauges a bar, each with its faults; none: one gauge a bar");
  s.Field("format", &RecorderOptions::format,
          "the record as a CSV table (csv) or as a scope exports it (tektronix_isf, tektronix_csv, "
          "lecroy_trc, picoscope_csv; volts)");
}

std::vector<ExportedChannel> ExportedChannels(const SynthConfig& c) {
  std::vector<std::string> columns;
  if (c.recorder.gauge.empty()) {
    columns = {"incident", "transmitted"};
  } else {
    for (const VirtualGaugeOptions& g : c.recorder.gauge) columns.push_back(g.column);
  }
  std::vector<ExportedChannel> out;
  for (std::size_t k = 0; k < columns.size(); ++k) {
    ExportedChannel e{columns[k], columns[k], "signals.csv"};
    switch (c.recorder.format) {
      case SignalFormat::kTektronixIsf:
        e.channel = fmt::format("CH{}", k + 1), e.file = e.channel + ".isf";
        break;
      case SignalFormat::kTektronixCsv:
        e.channel = fmt::format("CH{}", k + 1), e.file = "scope.csv";
        break;
      case SignalFormat::kLecroyTrc:
        e.channel = fmt::format("C{}", k + 1), e.file = e.channel + ".trc";
        break;
      case SignalFormat::kPicoscopeCsv:
        e.channel = fmt::format("Channel {}", static_cast<char>('A' + k)), e.file = "scope.csv";
        break;
      default:
        break;
    }
    out.push_back(std::move(e));
  }
  return out;
}

void SynthConfig::Describe(core::Schema<SynthConfig>& s) {
  s.Field("seed", &SynthConfig::seed, "random seed (gauge noise)");
  s.Table("bars", &SynthConfig::bars, "bars", true);
  s.Table("gauges", &SynthConfig::gauges, "gauge positions", true);
  s.Table("specimen", &SynthConfig::specimen, "specimen geometry", true);
  s.Table("striker", &SynthConfig::striker, "striker");
  s.Table("material", &SynthConfig::material, "specimen law");
  s.Table("recorder", &SynthConfig::recorder, "recorder");
  s.Table("signals", &SynthConfig::signals, "how the signals are written (units, bridge, sign)");
}

void SynthConfig::Validate(core::TableChecker& check) const {
  const SignalFormat f = recorder.format;
  if (f == SignalFormat::kAuto || f == SignalFormat::kLanlRaw) {
    check.Fail("recorder", fmt::format("recorder.format = \"{}\"", core::EnumToString(f)),
               "csv, tektronix_isf, tektronix_csv, lecroy_trc or picoscope_csv");
  }
  if (f != SignalFormat::kCsv && !signals.Volts()) {
    check.Fail("recorder",
               fmt::format("recorder.format = \"{}\" with signals.units = \"{}\"",
                           core::EnumToString(f), core::EnumToString(signals.units)),
               "units = \"volt\" or \"millivolt\" (a scope records volts)");
  }
  if (recorder.mode_shape && !recorder.dispersion) {
    check.Fail("recorder", "recorder.mode_shape without recorder.dispersion",
               "dispersion = true (the mode shape is the dispersive mode's)");
  }
  // A lab's record has 1e4 to 1e7 samples; past kMaxSamples the histories alone outgrow memory.
  constexpr double kMaxSamples = 2e7;
  const double samples = recorder.duration * recorder.sample_rate;
  if (!(samples <= kMaxSamples)) {
    check.Fail(
        "recorder.duration",
        fmt::format("recorder.duration = {} s at recorder.sample_rate = {} Hz: {:.3g} samples",
                    recorder.duration, recorder.sample_rate, samples),
        fmt::format("a record of at most {:.0e} samples", kMaxSamples));
  }
  if (!signals.file.empty()) {
    check.Fail("signals", "signals.file is set",
               "no file: synth writes signals.csv into its output folder");
  }
  if (!signals.gauge.empty()) {
    check.Fail("signals", "[[signals.gauge]] in a synth config",
               "[[recorder.gauge]]: the gauges synth records (it writes their [[signals.gauge]])");
  }
  if (!recorder.gauge.empty()) {
    for (const BarSide bar : {BarSide::kIncident, BarSide::kTransmitted}) {
      if (std::none_of(recorder.gauge.begin(), recorder.gauge.end(),
                       [&](const VirtualGaugeOptions& g) { return g.bar == bar; })) {
        check.Fail("recorder",
                   fmt::format("no [[recorder.gauge]] on the {} bar", core::EnumToString(bar)),
                   "at least one gauge a bar");
      }
    }
  }
}

namespace {

std::vector<double> IncidentAtGauge(const SynthConfig& c, const std::vector<double>& t) {
  const StrikerPulse pulse(c.striker, c.bars.WaveSpeed());
  std::vector<double> out(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) out[k] = pulse(t[k]);
  return out;
}

// What one of several gauges records of its bar's strain: sensitivity x (1 + bending) x the
// strain `delay` earlier (linear between samples), its own noise, the bridge, the range, the bits.
std::vector<double> RecordGauge(const SynthConfig& c, const VirtualGaugeOptions& g,
                                const std::vector<double>& strain, core::Rng rng, bool& clipped) {
  const std::size_t n = strain.size();
  const double dt = 1.0 / c.recorder.sample_rate;
  const double sign = c.signals.compression_positive ? 1.0 : -1.0;
  double k = c.signals.UnitScale();
  if (c.signals.Volts()) {
    const double nu = c.bars.Of(g.bar).poisson_ratio;
    k *= StrainPerVolt(g.bar == BarSide::kIncident ? c.signals.IncidentChain(nu)
                                                   : c.signals.TransmittedChain(nu));
  }
  const double range = g.range > 0 ? g.range : c.recorder.range;
  const double q =
      c.recorder.bits > 0 && range > 0 ? 2.0 * range / std::ldexp(1.0, c.recorder.bits) : 0.0;
  const double lag = g.delay / dt;
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) - lag;
    double s = 0.0;
    if (u >= 0) {
      const auto j = std::min(static_cast<std::size_t>(u), n - 2);
      const double f = u - static_cast<double>(j);
      s = (1.0 - f) * strain[j] + f * strain[j + 1];
    }
    const double noise = c.recorder.noise > 0 ? c.recorder.noise * rng.Normal() : 0.0;
    double value = sign * (g.sensitivity * (1.0 + g.bending) * s + noise) / k;
    if (range > 0 && std::abs(value) > range) {
      value = std::copysign(range, value);
      clipped = true;
    }
    if (q > 0) value = std::round(value / q) * q;
    out[i] = value;
  }
  return out;
}

void CheckSynth(const SynthConfig& c, std::size_t n, double pulse) {
  core::ErrorList errors;
  if (n < 64)
    errors.Add(core::Location{"", 0, 0, "recorder"}, fmt::format("the record has {} samples", n),
               "at least 64");
  if (2.0 * c.striker.rise_time > pulse) {
    errors.Add(
        core::Location{"", 0, 0, "striker.rise_time"},
        fmt::format("striker.rise_time = {} s with a {:.3g} s pulse", c.striker.rise_time, pulse),
        "at most half the pulse duration 2 L / c0");
  }
  if (c.recorder.bits > 0 && !(c.recorder.range > 0)) {
    errors.Add(core::Location{"", 0, 0, "recorder.range"},
               "recorder.bits set without recorder.range", "the full scale that the bits divide");
  }
  errors.ThrowIfAny();
}

// Specimen between the faces, F1 = F2 = F(e): v1 = c_i (2 eps_i - F / (E A)_i), v2 = c_t F / (E
// A)_t, so l de/dt = 2 c_i eps_i - F (c_i / (E A)_i + c_t / (E A)_t), by RK4 on sub-steps; then
// its stress, force and the face waves it sends back and on.
void SpecimenResponse(const SynthConfig& c, double dt, VirtualTest& v) {
  const std::size_t n = v.time.size();
  const BarOptions bar_i = c.bars.Incident(), bar_t = c.bars.Transmitted();
  const double c0 = c.bars.WaveSpeed(), ct = bar_t.WaveSpeed();
  const double ea_i = bar_i.AxialStiffness(), ea_t = bar_t.AxialStiffness();
  const double compliance = c0 / ea_i + ct / ea_t;  // m/s per N
  const double per_force = c.specimen.StressPerForce();
  const double l = c.specimen.GaugeLength();
  const auto force = [&](double e) { return c.material.Stress(e) / per_force; };
  const double tau = l / (c.material.MaxSlope() / per_force * compliance);
  const int sub = std::max(1, static_cast<int>(std::ceil(dt / (0.05 * tau))));
  const double h = dt / sub;
  v.strain.assign(n, 0.0);
  v.strain_rate.assign(n, 0.0);
  double e = 0.0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double a = v.face_incident[k];
    const double b = v.face_incident[k + 1];
    const auto rate = [&](double s, double strain) {
      const double ei = a + (b - a) * s / dt;
      return (2.0 * c0 * ei - compliance * force(strain)) / l;
    };
    for (int m = 0; m < sub; ++m) {
      const double s = m * h;
      const double k1 = rate(s, e);
      const double k2 = rate(s + 0.5 * h, e + 0.5 * h * k1);
      const double k3 = rate(s + 0.5 * h, e + 0.5 * h * k2);
      const double k4 = rate(s + h, e + h * k3);
      e += h * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0;
    }
    v.strain[k + 1] = e;
  }
  for (auto* x : {&v.stress, &v.force, &v.face_transmitted, &v.face_reflected}) x->resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    v.stress[k] = c.material.Stress(v.strain[k]);
    v.force[k] = v.stress[k] / per_force;
    v.face_transmitted[k] = v.force[k] / ea_t;
    v.face_reflected[k] = v.force[k] / ea_i - v.face_incident[k];
    v.strain_rate[k] = (2.0 * c0 * v.face_incident[k] - compliance * v.force[k]) / l;
  }
}

// The gauges' records: the incident gauge sees the incident and the reflected wave, the
// transmitted one the transmitted wave; each recorded with its noise stream.
void RecordGauges(const SynthConfig& c, const std::vector<double>& bar_incident,
                  const std::vector<double>& gauge_transmitted, VirtualTest& v) {
  core::Rng root(c.seed);
  if (c.recorder.gauge.empty()) {
    VirtualGaugeOptions incident, transmitted;
    transmitted.bar = BarSide::kTransmitted;
    v.incident = RecordGauge(c, incident, bar_incident, root.Stream("noise", 0), v.clipped);
    v.transmitted =
        RecordGauge(c, transmitted, gauge_transmitted, root.Stream("noise", 1), v.clipped);
    return;
  }
  for (std::size_t g = 0; g < c.recorder.gauge.size(); ++g) {
    const VirtualGaugeOptions& gauge = c.recorder.gauge[g];
    v.gauges.emplace_back(
        gauge.column,
        RecordGauge(c, gauge, gauge.bar == BarSide::kIncident ? bar_incident : gauge_transmitted,
                    root.Stream("gauge noise", g), v.clipped));
  }
}

}  // namespace

VirtualTest RunVirtualTest(const SynthConfig& c) {
  const double c0 = c.bars.WaveSpeed();
  const double dt = 1.0 / c.recorder.sample_rate;
  const auto n = static_cast<std::size_t>(std::llround(c.recorder.duration / dt));
  CheckSynth(c, n, 2.0 * c.striker.length / c0);
  VirtualTest v;
  v.time.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    v.time[k] = -c.recorder.pre_trigger + static_cast<double>(k) * dt;
  const std::vector<double> gauge_incident = IncidentAtGauge(c, v.time);
  const BarOptions bar_i = c.bars.Incident(), bar_t = c.bars.Transmitted();
  std::shared_ptr<const PhaseVelocityTable> table_i, table_t;
  if (c.recorder.dispersion) {
    table_i = PhaseVelocityTable::Shared(bar_i.poisson_ratio);
    table_t = PhaseVelocityTable::Shared(bar_t.poisson_ratio);
  }
  const BarWave wave_i{c0, 0.5 * bar_i.diameter, table_i.get()};
  const BarWave wave_t{bar_t.WaveSpeed(), 0.5 * bar_t.diameter, table_t.get()};
  const double li = c.gauges.incident_distance;
  const double lt = c.gauges.transmitted_distance;
  const double n_i = std::round(li / (c0 * dt));
  v.face_incident = Propagate(gauge_incident, dt, li, n_i * dt, wave_i);
  SpecimenResponse(c, dt, v);
  // Faces to gauges; the face grid is the record grid moved by n_i samples.
  const ModeShape shape = c.recorder.mode_shape ? ModeShape::kSectionToGauge : ModeShape::kNone;
  const std::vector<double> gauge_reflected =
      Propagate(v.face_reflected, dt, li, -n_i * dt, wave_i, shape);
  const std::vector<double> gauge_transmitted =
      Propagate(v.face_transmitted, dt, lt, -n_i * dt, wave_t, shape);
  const std::vector<double> surface_incident =
      shape == ModeShape::kNone ? gauge_incident
                                : Propagate(gauge_incident, dt, 0.0, 0.0, wave_i, shape);
  std::vector<double> bar_incident(n);
  for (std::size_t k = 0; k < n; ++k) bar_incident[k] = surface_incident[k] + gauge_reflected[k];
  RecordGauges(c, bar_incident, gauge_transmitted, v);
  v.face_time.resize(n);
  for (std::size_t k = 0; k < n; ++k) v.face_time[k] = v.time[k] + n_i * dt;
  return v;
}

namespace {

// The signals block of the reduce config: the file (or a scope's own files), the columns, the
// units and bridge of the written record, its recorder range.
SignalOptions ReduceSignals(const SynthConfig& c, const std::string& signals_file) {
  const std::vector<ExportedChannel> channels = ExportedChannels(c);
  const bool scope = c.recorder.format != SignalFormat::kCsv;
  const bool own_files = c.recorder.format == SignalFormat::kTektronixIsf ||
                         c.recorder.format == SignalFormat::kLecroyTrc;
  SignalOptions s;
  if (!own_files) s.file = scope ? channels.front().file : signals_file;
  if (scope) s.format = c.recorder.format;
  if (c.recorder.gauge.empty()) {
    s.incident_column = channels[0].channel;
    s.transmitted_column = channels[1].channel;
    if (own_files) {
      s.incident_file = channels[0].file;
      s.transmitted_file = channels[1].file;
    }
  }
  s.units = c.signals.units;
  s.compression_positive = c.signals.compression_positive;
  if (c.signals.Volts()) {
    s.bridge = c.signals.bridge;
    s.gauge_factor = c.signals.gauge_factor;
    s.excitation_voltage = c.signals.excitation_voltage;
    s.amplifier_gain = c.signals.amplifier_gain;
    if (c.signals.bridge == Bridge::kCalibrated) s.strain_per_volt = c.signals.strain_per_volt;
  }
  if (c.recorder.range > 0) s.clip_level = c.recorder.range;
  for (std::size_t k = 0; k < c.recorder.gauge.size(); ++k) {
    const VirtualGaugeOptions& g = c.recorder.gauge[k];
    GaugeChannelOptions out;
    out.bar = g.bar;
    out.column = channels[k].channel;
    if (own_files) out.file = channels[k].file;
    if (g.range > 0) out.clip_level = g.range;
    s.gauge.push_back(out);
  }
  return s;
}

}  // namespace

ShpbConfig ReduceConfigOf(const SynthConfig& c, const std::string& signals_file) {
  ShpbConfig r;
  r.bars = c.bars;
  r.gauges = c.gauges;
  r.specimen = c.specimen;
  r.signals = ReduceSignals(c, signals_file);
  r.analysis.dispersion_correction = c.recorder.dispersion;
  r.analysis.amplitude_correction = c.recorder.mode_shape;
  return r;
}

std::string ReduceConfigToml(const SynthConfig& c, const std::string& signals_file) {
  // The choices a reader may change, shown even at their defaults.
  std::vector<std::string_view> shown = {"bars.poisson_ratio", "specimen.kind"};
  if (c.recorder.format == SignalFormat::kCsv) {
    shown.insert(shown.end(),
                 {"signals.time_column", "signals.incident_column", "signals.transmitted_column"});
  }
  shown.push_back("signals.units");
  if (c.signals.Volts()) shown.insert(shown.end(), {"signals.bridge", "signals.gauge_factor"});
  shown.insert(shown.end(), {"signals.compression_positive", "analysis.dispersion_correction"});
  return core::ConfigToToml(ReduceConfigOf(c, signals_file),
                            "Reduce the virtual test written by `rocklab synth shpb`.", shown);
}

}  // namespace rocklab::shpb
