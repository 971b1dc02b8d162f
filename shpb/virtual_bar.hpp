// A virtual Split-Hopkinson bar: the ground truth for the reduction.
//
// Two 1D elastic bars and a specimen whose mass is neglected (so the forces on its faces are
// equal at every instant). The striker of length L_s and speed v (same material as the bars)
// sends an incident pulse of amplitude v / (2 c0) and duration 2 L_s / c0, with raised-cosine
// rise and fall of the given rise time, as it is seen at the incident gauge. At the faces, with
// compression positive, equilibrium and continuity give
//   eps_t = F(eps) / (E A),  eps_r = eps_t - eps_i,  d eps/dt = 2 c0 (eps_i - eps_t) / l,
// with F the specimen force at strain eps (l the gauge length; for a disc l = D and the law
// relates the indirect tensile stress 2F/(pi D t) to the nominal diametral strain). The ODE is
// integrated by classical Runge-Kutta on sub-steps far below the specimen's time constant.
// The waves reach the gauges through shpb/dispersion.hpp (with or without Pochhammer-Chree
// dispersion), then gauge noise, quantisation, the recorder range and the bridge turn them into
// what an oscilloscope would store.
//
// A pulse shaper (a soft disc on the impact face) is modelled by its two marks on the incident
// pulse: a long rise (rise_time, up to half the pulse) and a low tail after the pulse,
// tail_fraction of the amplitude decaying with time constant tail_time, pulse(s) = max(main(s),
// tail(s)). Several gauges a bar ([[recorder.gauge]]) each read the axial strain times their
// sensitivity (a loose gauge reads less), plus `bending` times it (opposite signs on opposite
// sides cancel in the mean), with noise of their own, their own recorder range and a channel
// delay: the faults a lab's record has, with the truth known.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "shpb/config.hpp"
#include "shpb/striker.hpp"

namespace rocklab::shpb {

enum class MaterialLaw { kElastic, kElasticDamage, kBrittle };

struct MaterialOptions {
  MaterialLaw law = MaterialLaw::kElastic;
  double youngs_modulus = 30e9;     // Pa, initial slope of stress against strain
  double peak_stress = 150e6;       // Pa, elastic_damage and brittle
  double damage_exponent = 4.0;     // -, elastic_damage: sigma = E e exp(-(e/e0)^m / m)
  double softening_strain = 0.001;  // -, brittle: strain over which the stress falls to zero
  // Stress at strain e (compression positive), and the largest slope for the step size.
  double Stress(double strain) const;
  double MaxSlope() const;
  static void Describe(core::Schema<MaterialOptions>& s);
};

struct VirtualGaugeOptions {
  BarSide bar = BarSide::kIncident;
  std::string column;
  double sensitivity = 1.0;  // what the gauge reads of the bar's strain
  double bending = 0.0;      // bending strain over the axial one at this gauge (signed)
  double range = 0.0;        // its recorder full scale in file units; 0: recorder.range
  double delay = 0.0;        // s, its channel lags the others by this
  static void Describe(core::Schema<VirtualGaugeOptions>& s);
};

struct RecorderOptions {
  double sample_rate = 10e6;    // Hz
  double pre_trigger = 100e-6;  // s before the incident pulse reaches its gauge
  double duration = 1e-3;       // s, whole record
  double noise = 0.0;           // strain, standard deviation of white gauge noise
  int bits = 0;                 // quantisation over [-range, range]; 0: none
  double range = 0.0;           // full scale in file units; 0: no range limit
  bool dispersion = true;       // Pochhammer-Chree dispersion between faces and gauges
  bool mode_shape = false;      // with dispersion, gauges read the first mode's surface strain
  std::vector<VirtualGaugeOptions> gauge;    // several gauges a bar; none: one a bar
  SignalFormat format = SignalFormat::kCsv;  // the record as a CSV table, or as a scope exports it
  static void Describe(core::Schema<RecorderOptions>& s);
};

struct SynthConfig {
  std::uint64_t seed = 1;
  BarOptions bars;
  GaugeOptions gauges;
  SpecimenOptions specimen;
  StrikerOptions striker;
  MaterialOptions material;
  RecorderOptions recorder;
  SignalOptions signals;  // units, bridge, sign of the written file (file is ignored)
  static void Describe(core::Schema<SynthConfig>& s);
  void Validate(core::TableChecker& check) const;
};

struct VirtualTest {
  // The record as an oscilloscope stores it.
  std::vector<double> time;      // s, recorder clock (0: incident front at its gauge)
  std::vector<double> incident;  // file units (one gauge a bar)
  std::vector<double> transmitted;
  std::vector<std::pair<std::string, std::vector<double>>>
      gauges;  // [[recorder.gauge]]: column, file units
  // The truth, on the specimen clock (the recorder time at which the specimen is in that state).
  std::vector<double> face_time;      // s
  std::vector<double> face_incident;  // strain
  std::vector<double> face_reflected;
  std::vector<double> face_transmitted;
  std::vector<double> stress;       // Pa (indirect tensile stress for a disc)
  std::vector<double> strain;       // -
  std::vector<double> strain_rate;  // 1/s
  std::vector<double> force;        // N, equal on both faces
  bool clipped = false;             // some sample hit the recorder range
};

VirtualTest RunVirtualTest(const SynthConfig& config);

// One recorded channel as synth exports it: its CSV column, the scope's name for it, its file.
struct ExportedChannel {
  std::string column, channel, file;
};
// The channels of `recorder.format` (CH1... in CH1.isf or one .csv; C1... in C1.trc; Channel A...).
std::vector<ExportedChannel> ExportedChannels(const SynthConfig& config);

// A reduce config that reads what RunVirtualTest wrote to `signals_file` (or, with a scope
// format, the files ExportedChannels names).
ShpbConfig ReduceConfigOf(const SynthConfig& config, const std::string& signals_file);
std::string ReduceConfigToml(const SynthConfig& config, const std::string& signals_file);

}  // namespace rocklab::shpb

template <>
struct rocklab::core::EnumNames<rocklab::shpb::MaterialLaw> {
  static constexpr std::array<std::pair<rocklab::shpb::MaterialLaw, std::string_view>, 3> kValues{
      {{rocklab::shpb::MaterialLaw::kElastic, "elastic"},
       {rocklab::shpb::MaterialLaw::kElasticDamage, "elastic_damage"},
       {rocklab::shpb::MaterialLaw::kBrittle, "brittle"}}};
};
