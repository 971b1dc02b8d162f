// Static (quasi-static) rock tests: uniaxial compression (UCT) and Brazilian disc (BDT).
//
// UCT (ISRM suggested method): compressive strength sigma_c = F_max / A_0 (thesis eq. 3.1), read
// by rock/uct_curve.hpp (tangent, secant and average modulus, Poisson's ratio, crack-damage
// stress at the volumetric strain's reversal, crack-initiation stress), as the DEM's UCT is.
// BDT: indirect tensile strength sigma_t = 2 F_max / (pi D t) (3.2); the modulus E_s from the
// indirect tensile stress against the centre gauge's horizontal strain, E_t = E_s A* (3.3) with
//   A* = (1 - nu)(1 - (D/L) arctan(2L/D)) + 2 D^2 (1 + nu) / (D^2 + 4 L^2)
// for a gauge of half-length L at the centre (derived in docs/static.md from the elastic disc
// solution; the thesis' printed eq. 3.4 has D^2 4L^2 where D^2 + 4L^2 belongs), and
// nu_t = E_t nu_c / E_c (3.5).
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "rock/uct_curve.hpp"

namespace rocklab::shpb {

enum class StaticKind { kUct, kBdt };

struct StaticSpecimen {
  double diameter = 0.0;            // m
  std::optional<double> length;     // m, UCT
  std::optional<double> thickness;  // m, BDT
  static void Describe(core::Schema<StaticSpecimen>& s);
};

struct StaticData {
  std::filesystem::path file;  // CSV, relative to the config
  std::string force_column = "force_N";
  double force_scale = 1.0;                              // N per file unit (1000 for kN)
  std::string axial_strain_column = "axial_strain";      // UCT
  std::string lateral_strain_column = "lateral_strain";  // UCT
  std::string strain_column =
      "horizontal_strain";           // BDT: centre gauge, along the unloaded diameter
  double strain_scale = 1.0;         // strain per file unit (1e-6 for microstrain)
  bool compression_positive = true;  // sign of the axial force and strain in the file
  static void Describe(core::Schema<StaticData>& s);
};

struct StaticAnalysis {
  std::array<double, 2> linear_range = {0.3, 0.6};  // fractions of the peak: average modulus, nu
  double tangent_width = 0.1;                       // fraction of the peak around 50 %
  static void Describe(core::Schema<StaticAnalysis>& s);
  void Validate(core::TableChecker& check) const;
};

// The compressive elastic properties a BDT needs for A* and nu_t (from a UCT).
struct CompressiveProperties {
  double youngs_modulus = 0.0;  // Pa, E_c
  double poisson_ratio = 0.0;   // -, nu_c
  static void Describe(core::Schema<CompressiveProperties>& s);
};

struct StaticConfig {
  StaticSpecimen specimen;
  StaticData data;
  StaticAnalysis analysis;
  double gauge_half_length = 0.0;                    // m, BDT centre gauge half-length L
  std::optional<CompressiveProperties> compression;  // BDT
  static void Describe(core::Schema<StaticConfig>& s);
  void Validate(core::TableChecker& check) const;
  // The files the analysis reads besides its config: the load-frame record.
  std::vector<std::filesystem::path> Inputs() const { return {data.file}; }
};

// The UCT readings (definitions in rock/uct_curve.hpp, shared with the DEM scenes).
using UctResult = rock::UctCurve;

struct BdtResult {
  std::vector<double> stress, strain;           // indirect tensile stress (Pa), centre gauge strain
  double tensile_strength = 0.0;                // Pa
  double indirect_modulus = 0.0;                // Pa, E_s over linear_range
  double a_star = 0.0;                          // -
  std::optional<double> tensile_modulus;        // Pa, E_t = E_s A*
  std::optional<double> tensile_poisson_ratio;  // nu_t = E_t nu_c / E_c
  std::vector<std::string> notes;
};

// A* for a disc of diameter D with a centre gauge of half-length L, Poisson's ratio nu.
double AStar(double diameter, double half_length, double nu);

UctResult AnalyseUct(const StaticConfig& config);
BdtResult AnalyseBdt(const StaticConfig& config);

// The analyses on arrays (compression positive, SI), for tests and other callers.
UctResult AnalyseUct(const std::vector<double>& force, const std::vector<double>& axial,
                     const std::vector<double>& lateral, double area,
                     const StaticAnalysis& analysis);
BdtResult AnalyseBdt(const std::vector<double>& force, const std::vector<double>& strain,
                     double diameter, double thickness, double half_length,
                     const std::optional<CompressiveProperties>& c, const StaticAnalysis& analysis);

}  // namespace rocklab::shpb

template <>
struct rocklab::core::EnumNames<rocklab::shpb::StaticKind> {
  static constexpr std::array<std::pair<rocklab::shpb::StaticKind, std::string_view>, 2> kValues{
      {{rocklab::shpb::StaticKind::kUct, "uct"}, {rocklab::shpb::StaticKind::kBdt, "bdt"}}};
};
