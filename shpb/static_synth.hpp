// Static test records with known answers (`rocklab synth static`).
//
// UCT: axial strain sigma/E plus a crack-closure toe c (1 - exp(-sigma/sigma_toe)); lateral
// strain -nu sigma/E minus a (sigma - CI)^2 above the crack-initiation stress, with
// a = (1 - 2 nu) / (4 E (CD - CI)) so that the volumetric strain eps_ax + 2 eps_lat reverses
// exactly at the crack-damage stress CD; loading to the peak, then a short drop.
// BDT: the centre gauge of half-length L reads eps = sigma_t A*(D, L, nu_c) / E_t, the elastic
// disc solution that defines A* (shpb/static_analysis.hpp).
// Both with optional white gauge noise from the seeded generator.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "shpb/static_analysis.hpp"

namespace rocklab::shpb {

struct StaticSynthConfig {
  std::uint64_t seed = 1;
  StaticKind kind = StaticKind::kUct;
  StaticSpecimen specimen;
  double youngs_modulus = 50e9;                      // Pa, E (uct) or E_t (bdt)
  double poisson_ratio = 0.25;                       // -, nu (uct)
  double peak_stress = 150e6;                        // Pa, UCS (uct) or tensile strength (bdt)
  double crack_initiation_stress = 60e6;             // Pa, uct
  double crack_damage_stress = 120e6;                // Pa, uct
  double toe_strain = 2e-4;                          // -, uct crack closure
  double toe_stress = 5e6;                           // Pa
  double gauge_half_length = 0.005;                  // m, bdt
  std::optional<CompressiveProperties> compression;  // bdt: E_c, nu_c
  int samples = 2000;                                // on the loading branch
  double noise = 0.0;                                // strain, standard deviation
  static void Describe(core::Schema<StaticSynthConfig>& s);
  void Validate(core::TableChecker& check) const;
};

struct StaticRecord {
  std::vector<double> force;     // N, compression positive
  std::vector<double> strain_a;  // uct axial / bdt centre (tension positive)
  std::vector<double> strain_b;  // uct lateral; empty for bdt
};

StaticRecord MakeStaticRecord(const StaticSynthConfig& config);
// The analysis config for the CSV that `rocklab synth static` writes beside it, and its file.
StaticConfig StaticConfigOf(const StaticSynthConfig& config, const std::string& data_file);
std::string StaticConfigToml(const StaticSynthConfig& config, const std::string& data_file);

}  // namespace rocklab::shpb
