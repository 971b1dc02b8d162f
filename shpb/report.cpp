#include "shpb/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <span>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/plot.hpp"
#include "shpb/scope.hpp"

namespace rocklab::shpb {

namespace {

nlohmann::json Optional(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// Peak and plateau of a history by the reduction's definitions.
struct Scalars {
  double peak = 0, time = 0, strain = 0, plateau = 0;
};

Scalars Measure(const std::vector<double>& time, const std::vector<double>& stress,
                const std::vector<double>& strain, const std::vector<double>& rate,
                double fraction) {
  Scalars s;
  const auto ip =
      static_cast<std::size_t>(std::max_element(stress.begin(), stress.end()) - stress.begin());
  s.peak = stress[ip];
  s.time = time[ip];
  s.strain = strain[ip];
  const auto [best_a, best_b] = LongestPlateau(rate, ip, fraction);
  double sum = 0;
  for (std::size_t j = best_a; j < best_b; ++j) sum += rate[j];
  s.plateau = best_b > best_a ? sum / static_cast<double>(best_b - best_a) : 0.0;
  return s;
}

}  // namespace

nlohmann::json ReductionSummary(const ReduceResult& r, const ShpbConfig& config) {
  nlohmann::json j;
  j["specimen_kind"] = std::string(core::EnumToString(config.specimen.kind));
  j["stress_measure"] = config.specimen.kind == SpecimenKind::kDisc
                            ? "indirect tensile stress 2F/(pi D t)"
                            : "axial stress F/A_s";
  j["stress_analysis"] = std::string(core::EnumToString(config.analysis.stress));
  j["strain_rate_analysis"] = std::string(core::EnumToString(config.analysis.strain_rate));
  j["dispersion_correction"] = config.analysis.dispersion_correction;
  j["amplitude_correction"] =
      config.analysis.dispersion_correction && config.analysis.amplitude_correction;
  j["dispersion_peak_change"] = r.dispersion_peak_change;
  j["peak_stress_Pa"] = r.peak_stress;
  j["time_of_peak_s"] = r.time_of_peak;
  j["strain_at_peak"] = r.strain_at_peak;
  j["strain_rate_at_peak_per_s"] = r.strain_rate_at_peak;
  j["strain_rate_plateau_per_s"] = r.plateau.mean;
  j["strain_rate_plateau_min_per_s"] = r.plateau.min;
  j["strain_rate_plateau_max_per_s"] = r.plateau.max;
  j["strain_rate_plateau_start_s"] = r.plateau.start;
  j["strain_rate_plateau_end_s"] = r.plateau.end;
  j["equilibrium_ratio_at_peak"] = r.equilibrium_ratio_at_peak;
  j["equilibrium_ratio_plateau"] = r.equilibrium_ratio_plateau;
  j["strain_rate_mean_loading_per_s"] = r.strain_rate_mean_loading;
  j["loading_start_s"] = r.loading_start;
  j["equilibrium_ratio_loading"] = r.equilibrium_ratio_loading;
  j["equilibrium_ok"] = r.equilibrium_ok;
  j["warnings"] = r.warnings;
  j["energy_incident_J"] = r.energy_incident;
  j["energy_reflected_J"] = r.energy_reflected;
  j["energy_transmitted_J"] = r.energy_transmitted;
  j["energy_absorbed_J"] = r.energy_absorbed;
  j["energy_absorbed_to_peak_J"] = r.energy_absorbed_to_peak;
  j["specific_energy_to_peak_J_per_m3"] = r.specific_energy_to_peak;
  j["crack_time_s"] = Optional(r.crack_time);
  j["crack_damage_stress_Pa"] = Optional(r.crack_damage_stress);
  j["crack_damage_ratio"] = Optional(r.crack_damage_ratio);
  if (config.specimen.kind == SpecimenKind::kDisc) j["tensile_strength_Pa"] = r.peak_stress;
  for (const auto& [name, w] :
       {std::pair{"incident", &r.incident_window}, std::pair{"reflected", &r.reflected_window},
        std::pair{"transmitted", &r.transmitted_window}}) {
    j[std::string(name) + "_window_start_s"] = w->start;
    j[std::string(name) + "_window_end_s"] = w->end;
    j[std::string(name) + "_onset_s"] = Optional(w->detected_onset);
  }
  j["alignment"] = std::string(core::EnumToString(config.analysis.alignment));
  j["reflected_shift_s"] = r.reflected_shift;
  j["transmitted_shift_s"] = r.transmitted_shift;
  j["incident_noise_strain"] = r.incident_noise;
  j["transmitted_noise_strain"] = r.transmitted_noise;
  nlohmann::json gauges = nlohmann::json::array();
  for (const GaugeReport& g : r.gauges) {
    gauges.push_back(
        {{"column", g.column},
         {"bar", std::string(core::EnumToString(g.bar))},
         {"use", g.use},
         {"averaged", g.use && g.dropped.empty()},
         {"dropped", g.dropped.empty() ? nlohmann::json(nullptr) : nlohmann::json(g.dropped)},
         {"pulse_peak_strain", g.peak}});
  }
  j["gauges"] = gauges;
  j["gauge_spread_incident"] = Optional(r.gauge_spread_incident);
  j["gauge_spread_transmitted"] = Optional(r.gauge_spread_transmitted);
  j["notes"] = r.notes;
  return j;
}

void WriteReduction(const core::OutputFolder& out, const ShpbConfig& config,
                    const BarRecord& record, const ReduceResult& r) {
  core::WriteSummary(out, "shpb reduce", ReductionSummary(r, config), core::ConfigToJson(config));
  const std::vector<core::CsvOutColumn> history = {
      {"time_s", r.time},
      {"stress_Pa", r.stress},
      {"strain", r.strain},
      {"strain_rate_per_s", r.strain_rate},
      {"front_force_N", r.front_force},
      {"back_force_N", r.back_force},
      {"stress_1wave_Pa", r.stress_1wave},
      {"stress_2wave_Pa", r.stress_2wave},
      {"stress_3wave_Pa", r.stress_3wave},
      {"strain_rate_1wave_per_s", r.strain_rate_1wave},
      {"strain_rate_2wave_per_s", r.strain_rate_2wave},
      {"strain_rate_3wave_per_s", r.strain_rate_3wave}};
  core::WriteCsv(out.File("history.csv"), history);
  const std::vector<core::CsvOutColumn> waves = {{"time_s", r.time},
                                                 {"incident", r.incident},
                                                 {"reflected", r.reflected},
                                                 {"transmitted", r.transmitted}};
  core::WriteCsv(out.File("waves.csv"), waves);

  std::vector<double> t_us(record.size());
  for (std::size_t i = 0; i < record.size(); ++i) t_us[i] = record.Time(i) * 1e6;
  core::LinePlot signals;
  signals.title = "gauge signals (compression positive) and pulse windows";
  signals.x_label = "time (us)";
  signals.y_label = "strain (-)";
  // Decimated here (min and max per pixel column), so that a long record is not copied whole.
  const auto columns = static_cast<std::size_t>(signals.width_px);
  signals.series = {core::DecimatedSeries("incident bar", t_us, record.incident, columns),
                    core::DecimatedSeries("transmitted bar", t_us, record.transmitted, columns)};
  signals.bands = {
      {r.incident_window.start * 1e6, r.incident_window.end * 1e6, "incident"},
      {r.reflected_window.start * 1e6, r.reflected_window.end * 1e6, "reflected"},
      {r.transmitted_window.start * 1e6, r.transmitted_window.end * 1e6, "transmitted"}};
  core::WriteLinePlot(signals, out.File("signals.png"));

  const std::vector<double> time_us = core::Scaled(r.time, 1e6);
  const bool disc = config.specimen.kind == SpecimenKind::kDisc;
  core::LinePlot history_plot;
  history_plot.title = disc ? "indirect tensile stress and strain rate" : "stress and strain rate";
  history_plot.x_label = "time at the specimen (us)";
  history_plot.y_label = disc ? "tensile stress 2F/(pi D t) (MPa)" : "stress (MPa)";
  history_plot.y2_label = "strain rate (1/s)";
  history_plot.series = {
      core::Series("stress", time_us, core::Scaled(r.stress, 1e-6)),
      core::Series("strain rate", time_us, r.strain_rate, core::SeriesStyle::kLines, true)};
  if (r.crack_time) history_plot.markers.push_back({*r.crack_time * 1e6, "crack"});
  history_plot.markers.push_back({r.time_of_peak * 1e6, "peak"});
  core::WriteLinePlot(history_plot, out.File("stress_strain_rate.png"));

  core::LinePlot curve;
  curve.title =
      disc ? "indirect tensile stress against nominal diametral strain" : "stress against strain";
  curve.x_label = disc ? "nominal diametral strain (-)" : "strain (-)";
  curve.y_label = history_plot.y_label;
  curve.series = {core::Series("1-wave", r.strain, core::Scaled(r.stress_1wave, 1e-6)),
                  core::Series("2-wave", r.strain, core::Scaled(r.stress_2wave, 1e-6)),
                  core::Series("3-wave", r.strain, core::Scaled(r.stress_3wave, 1e-6))};
  core::WriteLinePlot(curve, out.File("stress_strain.png"));

  core::LinePlot forces;
  forces.title =
      fmt::format("specimen face forces (F1/F2 = {:.3f} at the peak)", r.equilibrium_ratio_at_peak);
  forces.x_label = "time at the specimen (us)";
  forces.y_label = "force (kN)";
  forces.series = {
      core::Series("front F1 = EA(eps_i + eps_r)", time_us, core::Scaled(r.front_force, 1e-3)),
      core::Series("back F2 = EA eps_t", time_us, core::Scaled(r.back_force, 1e-3))};
  core::WriteLinePlot(forces, out.File("forces.png"));
}

std::vector<core::CsvOutColumn> SignalColumns(const VirtualTest& v) {
  std::vector<core::CsvOutColumn> columns = {{"time_s", v.time}};
  if (v.gauges.empty()) {
    columns.push_back({"incident", v.incident});
    columns.push_back({"transmitted", v.transmitted});
  }
  for (const auto& [name, values] : v.gauges) columns.push_back({name, values});
  return columns;
}

nlohmann::json TruthSummary(const VirtualTest& v, const SynthConfig& config,
                            double plateau_fraction) {
  const Scalars s = Measure(v.face_time, v.stress, v.strain, v.strain_rate, plateau_fraction);
  nlohmann::json j;
  j["peak_stress_Pa"] = s.peak;
  j["time_of_peak_s"] = s.time;
  j["strain_at_peak"] = s.strain;
  j["strain_rate_plateau_per_s"] = s.plateau;
  j["incident_amplitude_strain"] = config.striker.velocity / (2.0 * config.bars.WaveSpeed());
  j["incident_duration_s"] = 2.0 * config.striker.length / config.bars.WaveSpeed();
  j["clipped"] = v.clipped;
  return j;
}

namespace {

// The record as the scope of recorder.format saves it: volts, each channel on the range the
// recorder had (recorder.range, a gauge's own), or twice its largest swing.
void WriteScopeExport(const core::OutputFolder& out, const SynthConfig& config,
                      const VirtualTest& v) {
  const std::vector<core::CsvOutColumn> columns = SignalColumns(v);
  const std::vector<ExportedChannel> channels = ExportedChannels(config);
  const double volts = config.signals.units == SignalUnit::kMillivolt ? 1e-3 : 1.0;
  std::vector<ScopeTrace> traces;
  for (std::size_t k = 0; k < channels.size(); ++k) {
    ScopeTrace t;
    t.name = config.recorder.format == SignalFormat::kPicoscopeCsv
                 ? std::string(1, static_cast<char>('A' + k))
                 : channels[k].channel;
    t.t0 = v.time.front();
    t.dt = v.time[1] - v.time[0];
    const std::span<const double> values = columns[k + 1].values;
    double top = 0.0;
    for (const double x : values) {
      t.volts.push_back(x * volts);
      top = std::max(top, std::abs(x * volts));
    }
    const double own = config.recorder.gauge.empty() ? 0.0 : config.recorder.gauge[k].range;
    const double range = (own > 0 ? own : config.recorder.range) * volts;
    t.high = range > 0 ? range : std::max(2.0 * top, 1e-3);
    t.low = -*t.high;
    traces.push_back(std::move(t));
  }
  switch (config.recorder.format) {
    case SignalFormat::kTektronixIsf:
      for (std::size_t k = 0; k < traces.size(); ++k)
        WriteTektronixIsf(out.File(channels[k].file), traces[k], 2);
      break;
    case SignalFormat::kLecroyTrc:
      for (std::size_t k = 0; k < traces.size(); ++k)
        WriteLecroyTrc(out.File(channels[k].file), traces[k]);
      break;
    case SignalFormat::kTektronixCsv:
      WriteTektronixCsv(out.File(channels.front().file), traces);
      break;
    case SignalFormat::kPicoscopeCsv:
      WritePicoscopeCsv(out.File(channels.front().file), traces);
      break;
    default:
      break;
  }
}

}  // namespace

void WriteVirtualTest(const core::OutputFolder& out, const SynthConfig& config,
                      const VirtualTest& v) {
  core::WriteCsv(out.File("signals.csv"), SignalColumns(v));
  if (config.recorder.format != SignalFormat::kCsv) WriteScopeExport(out, config, v);
  const std::vector<core::CsvOutColumn> truth = {{"time_s", v.face_time},
                                                 {"stress_Pa", v.stress},
                                                 {"strain", v.strain},
                                                 {"strain_rate_per_s", v.strain_rate},
                                                 {"force_N", v.force},
                                                 {"incident", v.face_incident},
                                                 {"reflected", v.face_reflected},
                                                 {"transmitted", v.face_transmitted}};
  core::WriteCsv(out.File("truth.csv"), truth);
  core::WriteFileAtomic(out.File("shpb.toml"), ReduceConfigToml(config, "signals.csv"));
  core::WriteSummary(out, "synth shpb", TruthSummary(v, config), core::ConfigToJson(config));

  core::LinePlot plot;
  plot.title = "virtual bar: recorded signals";
  plot.x_label = "time (us)";
  plot.y_label = config.signals.units == SignalUnit::kVolt          ? "gauge signal (V)"
                 : config.signals.units == SignalUnit::kMillivolt   ? "gauge signal (mV)"
                 : config.signals.units == SignalUnit::kMicrostrain ? "gauge strain (microstrain)"
                                                                    : "gauge strain (-)";
  const std::vector<double> t_us = core::Scaled(v.time, 1e6);
  const std::vector<core::CsvOutColumn> columns = SignalColumns(v);
  for (std::size_t c = 1; c < columns.size(); ++c) {
    plot.series.push_back(
        core::Series(columns[c].header, t_us,
                     std::vector<double>(columns[c].values.begin(), columns[c].values.end())));
  }
  core::WriteLinePlot(plot, out.File("signals.png"));
}

void WriteUct(const core::OutputFolder& out, const StaticConfig& config, const UctResult& r) {
  nlohmann::json j;
  j["ucs_Pa"] = r.peak_stress;
  j["strain_at_peak"] = r.strain_at_peak;
  j["tangent_modulus_Pa"] = r.tangent_modulus;
  j["secant_modulus_Pa"] = r.secant_modulus;
  j["average_modulus_Pa"] = r.average_modulus;
  j["youngs_modulus_Pa"] = r.tangent_modulus;
  j["poisson_ratio"] = r.poisson_ratio;
  j["crack_initiation_stress_Pa"] = Optional(r.crack_initiation_stress);
  j["crack_damage_stress_Pa"] = Optional(r.crack_damage_stress);
  j["crack_initiation_ratio"] = r.crack_initiation_stress
                                    ? nlohmann::json(*r.crack_initiation_stress / r.peak_stress)
                                    : nullptr;
  j["crack_damage_ratio"] =
      r.crack_damage_stress ? nlohmann::json(*r.crack_damage_stress / r.peak_stress) : nullptr;
  j["notes"] = r.notes;
  core::WriteSummary(out, "static uct", j, core::ConfigToJson(config));
  const std::vector<core::CsvOutColumn> history = {
      {"stress_Pa", r.stress},
      {"axial_strain", r.axial_strain},
      {"lateral_strain", r.lateral_strain},
      {"volumetric_strain", r.volumetric_strain},
      {"crack_volumetric_strain", r.crack_volumetric_strain}};
  core::WriteCsv(out.File("history.csv"), history);
  core::LinePlot plot;
  plot.title = "uniaxial compression: stress against axial, lateral and volumetric strain";
  plot.x_label = "strain (-), compression positive";
  plot.y_label = "stress (MPa)";
  const std::vector<double> mpa = core::Scaled(r.stress, 1e-6);
  plot.series = {core::Series("axial", r.axial_strain, mpa),
                 core::Series("lateral", r.lateral_strain, mpa),
                 core::Series("volumetric", r.volumetric_strain, mpa),
                 core::Series("crack volumetric", r.crack_volumetric_strain, mpa)};
  core::WriteLinePlot(plot, out.File("stress_strain.png"));
}

void WriteBdt(const core::OutputFolder& out, const StaticConfig& config, const BdtResult& r) {
  nlohmann::json j;
  j["tensile_strength_Pa"] = r.tensile_strength;
  j["indirect_modulus_Pa"] = r.indirect_modulus;
  j["a_star"] = r.tensile_modulus ? nlohmann::json(r.a_star) : nullptr;
  j["tensile_modulus_Pa"] = Optional(r.tensile_modulus);
  j["tensile_poisson_ratio"] = Optional(r.tensile_poisson_ratio);
  j["notes"] = r.notes;
  core::WriteSummary(out, "static bdt", j, core::ConfigToJson(config));
  const std::vector<core::CsvOutColumn> history = {{"stress_Pa", r.stress}, {"strain", r.strain}};
  core::WriteCsv(out.File("history.csv"), history);
  core::LinePlot plot;
  plot.title = "Brazilian disc: indirect tensile stress against centre strain";
  plot.x_label = "horizontal strain at the centre (-), tension positive";
  plot.y_label = "indirect tensile stress 2F/(pi D t) (MPa)";
  plot.series = {core::Series("measured", r.strain, core::Scaled(r.stress, 1e-6))};
  core::WriteLinePlot(plot, out.File("stress_strain.png"));
}

}  // namespace rocklab::shpb
