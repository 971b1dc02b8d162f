// The SHPB reduction: gauge signals to the specimen's stress, strain-rate and strain histories.
//
// Steps: baseline removal from the pre-trigger part; pulse detection (or the user's windows);
// geometry checks (pulses that overlap at a gauge or run past the record end); clipping check;
// each pulse moved from its gauge to the specimen face (shpb/dispersion.hpp), all on one time
// axis, the specimen clock (recorder time at which the specimen feels the load); then 1D wave
// theory, equations (3.6)-(3.10) of the founding thesis with compression positive:
//   front force  F1 = E A (eps_i + eps_r),   back force  F2 = E A eps_t
//   stress       1-wave F2 / A_s, 2-wave F1 / A_s, 3-wave (F1 + F2) / (2 A_s)
//   strain rate  1-wave -2 c0 eps_r / l_s,   3-wave c0 (eps_i - eps_r - eps_t) / l_s
//   strain       the time integral of the strain rate from the start of the window.
// For a disc the stress is the indirect tensile stress 2F / (pi D t) (3.2) and the strain the
// nominal diametral strain (platen approach / D). The peak, the strain-rate plateau, the
// equilibrium ratio F1/F2 and, with a crack time, the crack-damage stress complete the result.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "shpb/config.hpp"
#include "shpb/record.hpp"

namespace rocklab::shpb {

// A pulse window at its gauge, in recorder time.
struct GaugeWindow {
  double start = 0.0;                    // s
  double end = 0.0;                      // s
  std::optional<double> detected_onset;  // s, where the signal itself starts rising
};

struct StrainRatePlateau {
  double mean = 0.0;   // 1/s
  double min = 0.0;    // 1/s
  double max = 0.0;    // 1/s
  double start = 0.0;  // s, specimen clock
  double end = 0.0;    // s
};

// A gauge of the record as the reduction used it.
struct GaugeReport {
  std::string column;
  BarSide bar = BarSide::kIncident;
  bool use = true;      // the config's
  std::string dropped;  // why it was left out of the average (clipped); empty: averaged when in use
  double peak = 0.0;    // strain, its largest value in its bar's pulse window
};

struct ReduceResult {
  // Histories on the specimen clock, one value per sample of the analysis window.
  std::vector<double> time;      // s
  std::vector<double> incident;  // strain at the face, compression positive
  std::vector<double> reflected;
  std::vector<double> transmitted;
  std::vector<double> front_force;   // N
  std::vector<double> back_force;    // N
  std::vector<double> stress_1wave;  // Pa
  std::vector<double> stress_2wave;
  std::vector<double> stress_3wave;
  // One bar material: 1-wave -2 c0 eps_r / l, 2-wave 2 c0 (eps_i - eps_t) / l (eps_r = eps_t -
  // eps_i in equilibrium), 3-wave c0 (eps_i - eps_r - eps_t) / l; docs/shpb.md for two.
  std::vector<double> strain_rate_1wave;  // 1/s
  std::vector<double> strain_rate_2wave;  // 1/s
  std::vector<double> strain_rate_3wave;  // 1/s
  std::vector<double> stress;             // Pa, the configured analysis
  std::vector<double> strain_rate;        // 1/s, the configured analysis
  std::vector<double> strain;             // -

  GaugeWindow incident_window;
  GaugeWindow reflected_window;
  GaugeWindow transmitted_window;
  // How far the alignment (onsets, or the user's windows) moved the reflected and transmitted
  // windows from where the bars' travel times put them; 0 with alignment = "geometry".
  double reflected_shift = 0.0;    // s
  double transmitted_shift = 0.0;  // s
  double incident_noise = 0.0;     // strain, pre-trigger standard deviation
  double transmitted_noise = 0.0;
  std::vector<GaugeReport> gauges;  // every gauge of the record
  // Several gauges on a bar: the largest RMS departure of one from their mean over the pulse,
  // over the mean's peak (unset with one gauge).
  std::optional<double> gauge_spread_incident, gauge_spread_transmitted;

  double peak_stress = 0.0;  // Pa
  // The peak of the configured stress against the same from waves moved at c0 (no dispersion
  // correction), less 1: what the phase (and amplitude) correction did; 0 without it.
  double dispersion_peak_change = 0.0;
  double time_of_peak = 0.0;  // s
  double strain_at_peak = 0.0;
  double strain_rate_at_peak = 0.0;        // 1/s
  double equilibrium_ratio_at_peak = 0.0;  // F1 / F2
  double equilibrium_ratio_plateau = 0.0;  // mean F1 / F2 over the strain-rate plateau
  StrainRatePlateau plateau;
  // The loading branch: from where the stress last rises through half its peak to the peak.
  double loading_start = 0.0;  // s, specimen clock
  double strain_rate_mean_loading =
      0.0;  // 1/s, mean over the loading branch (the rate rock labs report)
  double equilibrium_ratio_loading = 0.0;  // mean F1 / F2 over the loading branch
  bool equilibrium_ok = true;              // |that - 1| <= analysis.equilibrium_tolerance
  std::vector<std::string> warnings;       // readings that cannot be trusted as they stand
  // The waves' energies over the analysis window, W = E A c0 integral eps^2 dt (J), and what the
  // specimen took: W_i - W_r - W_t, over the window and up to the peak, and that per volume.
  double energy_incident = 0.0, energy_reflected = 0.0, energy_transmitted = 0.0;
  double energy_absorbed = 0.0, energy_absorbed_to_peak = 0.0;
  double specific_energy_to_peak = 0.0;       // J/m^3
  std::optional<double> crack_time;           // s
  std::optional<double> crack_damage_stress;  // Pa
  std::optional<double> crack_damage_ratio;   // crack-damage stress / peak stress
  std::vector<std::string> notes;             // interpretations worth telling the user
};

ReduceResult Reduce(const ShpbConfig& config, const BarRecord& record);

struct PeakEstimate {
  double index = 0.0;  // fractional sample index of the peak
  double value = 0.0;
};

// The top of the least-squares quartic through v[ip - half_width, ip + half_width]; the
// sample itself when the fitted top is not inside that range.
PeakEstimate RefinePeak(std::span<const double> v, std::size_t ip, std::size_t half_width);
// Where to fit the peak: the centre (largest running mean) and the half width over which the
// running mean stays within 5 % of it.
std::pair<std::size_t, std::size_t> PeakWindow(std::span<const double> v);

// The strain-rate plateau: the longest run [a, b) of samples within [0, last] whose rates are
// positive and all within [fraction x the run's largest rate, the run's largest rate].
std::pair<std::size_t, std::size_t> LongestPlateau(std::span<const double> rate, std::size_t last,
                                                   double fraction);

}  // namespace rocklab::shpb
