// The `rocklab shpb reduce` configuration: bars, gauges, specimen, signals, analysis choices.
//
// Keys and units as in docs/shpb.md (generated from these schemas). Everything is SI; times are
// on the recorder's clock (the time column of the signal file).
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "shpb/bridge.hpp"

namespace rocklab::shpb {

enum class SpecimenKind { kCylinder, kDisc };
enum class WaveAnalysis { kOneWave, kTwoWave, kThreeWave };
enum class Alignment { kGeometry, kOnset, kFoot };
enum class BarSide { kIncident, kTransmitted };
// What a signal file is: found from its extension and first lines (auto), or named.
enum class SignalFormat {
  kAuto,
  kCsv,
  kLanlRaw,
  kTektronixIsf,
  kTektronixCsv,
  kLecroyTrc,
  kPicoscopeCsv
};

// The transmitted bar where it differs from the incident one ([bars.transmitted]): each key
// unset is the incident bar's. A new material (E or rho) without its own wave_speed takes
// sqrt(E / rho), not the incident bar's measured one.
struct BarOverride {
  std::optional<double> youngs_modulus;  // Pa
  std::optional<double> density;         // kg/m^3
  std::optional<double> diameter;        // m
  std::optional<double> poisson_ratio;   // -
  std::optional<double> wave_speed;      // m/s
  static void Describe(core::Schema<BarOverride>& s);
};

struct BarOptions {
  double youngs_modulus = 0.0;             // Pa
  double density = 0.0;                    // kg/m^3
  double diameter = 0.0;                   // m
  double poisson_ratio = 0.29;             // -, for dispersion correction and full bridges
  std::optional<double> wave_speed;        // m/s; sqrt(E / rho) when unset
  std::optional<BarOverride> transmitted;  // the transmitted bar, where it differs
  double WaveSpeed() const;                // m/s
  double Area() const;                     // m^2
  double AxialStiffness() const { return youngs_modulus * Area(); }  // E A, N
  // Each bar on its own (without `transmitted`): the incident bar is [bars] itself.
  BarOptions Incident() const;
  BarOptions Transmitted() const;
  BarOptions Of(BarSide side) const {
    return side == BarSide::kIncident ? Incident() : Transmitted();
  }
  static void Describe(core::Schema<BarOptions>& s);
  // The keys beyond E, density and diameter (poisson_ratio, wave_speed, [bars.transmitted]), for
  // this struct and those that extend it (dem::BarOptions).
  template <class T>
  static void DescribeBeyondMaterial(core::Schema<T>& s);
};

template <class T>
void BarOptions::DescribeBeyondMaterial(core::Schema<T>& s) {
  s.Field("poisson_ratio", &BarOptions::poisson_ratio,
          "Poisson's ratio of the bars (dispersion correction, full bridges)")
      .Min(0.05)
      .Below(0.5);
  s.Field("wave_speed", &BarOptions::wave_speed, "bar wave speed; sqrt(E/rho) when unset")
      .Unit("m/s")
      .Above(0);
  s.Table("transmitted", &BarOptions::transmitted,
          "the transmitted bar where it differs from the incident one ([bars] above): any of the "
          "keys above");
}

struct GaugeOptions {
  double incident_distance = 0.0;     // m, incident gauge to the specimen face
  double transmitted_distance = 0.0;  // m, specimen face to the transmitted gauge
  static void Describe(core::Schema<GaugeOptions>& s);
};

struct SpecimenOptions {
  SpecimenKind kind = SpecimenKind::kCylinder;
  double diameter = 0.0;            // m
  std::optional<double> length;     // m, cylinder
  std::optional<double> thickness;  // m, disc
  // Length over which strain is measured: the cylinder length, or the disc diameter (nominal
  // diametral strain = platen approach / D).
  double GaugeLength() const;
  // Stress from a force: F / A (cylinder), 2 F / (pi D t) (disc, eq. 3.2).
  double StressPerForce() const;
  double Volume() const;  // m^3
  static void Describe(core::Schema<SpecimenOptions>& s);
  void Validate(core::TableChecker& check) const;
};

// One gauge of several on a bar ([[signals.gauge]]): its column, and the gauge-chain keys where
// they differ from [signals]'. The gauges of a bar are checked one by one and averaged (two
// gauges on opposite sides cancel the bar's bending); `use = false` masks one.
struct GaugeChannelOptions {
  BarSide bar = BarSide::kIncident;
  std::string column;
  std::optional<std::filesystem::path> file;  // its own file (a scope's one-channel .isf, .trc)
  std::optional<double> gauge_factor;
  std::optional<double> excitation_voltage;  // V
  std::optional<double> amplifier_gain;
  std::optional<double> strain_per_volt;  // 1/V
  std::optional<double> clip_level;       // recorder limit in file units
  bool use = true;
  static void Describe(core::Schema<GaugeChannelOptions>& s);
};

// What a record's gauge columns hold: strain (or microstrain), or bridge volts (or millivolts).
enum class SignalUnit { kStrain, kMicrostrain, kVolt, kMillivolt };

struct SignalOptions {
  std::filesystem::path file;  // CSV, LANL .raw or scope export, relative to the config
  SignalFormat format = SignalFormat::kAuto;
  std::optional<std::filesystem::path> incident_file;     // the incident channel's own file
  std::optional<std::filesystem::path> transmitted_file;  // the transmitted channel's own file
  std::string time_column = "time_s";
  std::string incident_column = "incident";
  std::string transmitted_column = "transmitted";
  SignalUnit units = SignalUnit::kStrain;
  Bridge bridge = Bridge::kHalf;                         // for volts
  double gauge_factor = 2.0;                             // -
  double excitation_voltage = 0.0;                       // V
  double amplifier_gain = 1.0;                           // -
  double strain_per_volt = 0.0;                          // 1/V, bridge = "calibrated"
  std::optional<double> transmitted_gauge_factor;        // overrides for the transmitted channel
  std::optional<double> transmitted_excitation_voltage;  // V
  std::optional<double> transmitted_amplifier_gain;
  bool compression_positive = true;        // sign of compression in the file
  std::optional<double> clip_level;        // recorder limit in file units; none: auto-detect
  double time_scale = 1.0;                 // multiplies the time column (1e-6 for microseconds)
  std::vector<GaugeChannelOptions> gauge;  // several gauges a bar, instead of the two columns
  bool Volts() const { return units == SignalUnit::kVolt || units == SignalUnit::kMillivolt; }
  // A file unit in strain or volts: 1e-6 for microstrain, 1e-3 for millivolts, else 1.
  double UnitScale() const {
    return units == SignalUnit::kMicrostrain ? 1e-6 : units == SignalUnit::kMillivolt ? 1e-3 : 1.0;
  }
  GaugeChain IncidentChain(double poisson_ratio) const;
  GaugeChain TransmittedChain(double poisson_ratio) const;
  GaugeChain ChainOf(const GaugeChannelOptions& g, double poisson_ratio) const;
  static void Describe(core::Schema<SignalOptions>& s);
  void Validate(core::TableChecker& check) const;
};

struct CrackOptions {
  double time = 0.0;  // s, on the recorder clock (from DIC)
  static void Describe(core::Schema<CrackOptions>& s);
};

struct WindowOptions {
  std::optional<std::array<double, 2>> incident;  // s, [start, end] at the incident gauge
  std::optional<double> reflected_start;          // s, at the incident gauge
  std::optional<double> transmitted_start;        // s, at the transmitted gauge
  static void Describe(core::Schema<WindowOptions>& s);
};

struct AnalysisOptions {
  bool dispersion_correction = true;
  bool amplitude_correction =
      false;  // Tyas & Pope's M1 M2 besides the phases (needs dispersion_correction)
  WaveAnalysis stress = WaveAnalysis::kOneWave;       // which face force gives the stress
  WaveAnalysis strain_rate = WaveAnalysis::kOneWave;  // 1-wave: -2 c0 eps_r / l
  Alignment alignment = Alignment::kGeometry;
  double threshold_fraction = 0.1;  // -, pulse detection level as a fraction of the peak
  double plateau_fraction = 0.9;    // -, strain-rate plateau: where rate >= this x its maximum
  double equilibrium_tolerance =
      0.2;  // -, |F1/F2 - 1| the loading branch may show before a warning
  double gauge_spread_tolerance =
      0.05;  // -, gauges of one bar may differ by this of the pulse before a warning
  double baseline_duration = 0.0;  // s of pre-trigger for the baseline; 0: automatic
  static void Describe(core::Schema<AnalysisOptions>& s);
};

struct ShpbConfig {
  BarOptions bars;
  GaugeOptions gauges;
  SpecimenOptions specimen;
  SignalOptions signals;
  std::optional<CrackOptions> crack;
  WindowOptions windows;
  AnalysisOptions analysis;
  static void Describe(core::Schema<ShpbConfig>& s);
  void Validate(core::TableChecker& check) const;
  // The files a reduction reads besides its config: the gauge record.
  std::vector<std::filesystem::path> Inputs() const;
};

}  // namespace rocklab::shpb

template <>
struct rocklab::core::EnumNames<rocklab::shpb::SignalFormat> {
  static constexpr std::array<std::pair<rocklab::shpb::SignalFormat, std::string_view>, 7> kValues{
      {{rocklab::shpb::SignalFormat::kAuto, "auto"},
       {rocklab::shpb::SignalFormat::kCsv, "csv"},
       {rocklab::shpb::SignalFormat::kLanlRaw, "lanl_raw"},
       {rocklab::shpb::SignalFormat::kTektronixIsf, "tektronix_isf"},
       {rocklab::shpb::SignalFormat::kTektronixCsv, "tektronix_csv"},
       {rocklab::shpb::SignalFormat::kLecroyTrc, "lecroy_trc"},
       {rocklab::shpb::SignalFormat::kPicoscopeCsv, "picoscope_csv"}}};
};
template <>
struct rocklab::core::EnumNames<rocklab::shpb::SpecimenKind> {
  static constexpr std::array<std::pair<rocklab::shpb::SpecimenKind, std::string_view>, 2> kValues{
      {{rocklab::shpb::SpecimenKind::kCylinder, "cylinder"},
       {rocklab::shpb::SpecimenKind::kDisc, "disc"}}};
};
template <>
struct rocklab::core::EnumNames<rocklab::shpb::WaveAnalysis> {
  static constexpr std::array<std::pair<rocklab::shpb::WaveAnalysis, std::string_view>, 3> kValues{
      {{rocklab::shpb::WaveAnalysis::kOneWave, "1-wave"},
       {rocklab::shpb::WaveAnalysis::kTwoWave, "2-wave"},
       {rocklab::shpb::WaveAnalysis::kThreeWave, "3-wave"}}};
};
template <>
struct rocklab::core::EnumNames<rocklab::shpb::BarSide> {
  static constexpr std::array<std::pair<rocklab::shpb::BarSide, std::string_view>, 2> kValues{
      {{rocklab::shpb::BarSide::kIncident, "incident"},
       {rocklab::shpb::BarSide::kTransmitted, "transmitted"}}};
};
template <>
struct rocklab::core::EnumNames<rocklab::shpb::Alignment> {
  static constexpr std::array<std::pair<rocklab::shpb::Alignment, std::string_view>, 3> kValues{
      {{rocklab::shpb::Alignment::kGeometry, "geometry"},
       {rocklab::shpb::Alignment::kOnset, "onset"},
       {rocklab::shpb::Alignment::kFoot, "foot"}}};
};

template <>
struct rocklab::core::EnumNames<rocklab::shpb::SignalUnit> {
  static constexpr std::array<std::pair<rocklab::shpb::SignalUnit, std::string_view>, 4> kValues{
      {{rocklab::shpb::SignalUnit::kStrain, "strain"},
       {rocklab::shpb::SignalUnit::kMicrostrain, "microstrain"},
       {rocklab::shpb::SignalUnit::kVolt, "volt"},
       {rocklab::shpb::SignalUnit::kMillivolt, "millivolt"}}};
};
