#include "shpb/static_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::shpb {
namespace {

// The elastic disc under a diametral line load (Frocht; Hondros with a vanishing arc): along the
// unloaded diameter, with sigma_t = 2P/(pi D t) and u = 2x/D,
//   sigma_xx = sigma_t ((1 - u^2)/(1 + u^2))^2,  sigma_yy = -sigma_t (4/(1 + u^2)^2 - 1).
// A gauge of half-length L reads the mean of eps_xx = (sigma_xx - nu sigma_yy)/E, so
// E = E_s A* with A* = mean over the gauge of (sigma_xx - nu sigma_yy)/sigma_t. Integrated here
// by composite Simpson, independently of the closed form in AStar.
double AStarBySimpson(double d, double l, double nu) {
  const int n = 20000;
  const double h = l / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double u = 2.0 * (i * h) / d;
    const double sxx = std::pow((1 - u * u) / (1 + u * u), 2);
    const double syy = -(4.0 / std::pow(1 + u * u, 2) - 1.0);
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    sum += w * (sxx - nu * syy);
  }
  return sum * h / 3.0 / l;
}

TEST(AStar, MatchesNumericalIntegrationOfTheElasticField) {
  for (double d : {0.04, 0.05, 0.1}) {
    for (double ratio : {0.05, 0.1, 0.2, 0.3, 0.5}) {
      for (double nu : {0.1, 0.25, 0.35}) {
        const double l = ratio * d;
        EXPECT_NEAR(AStar(d, l, nu), AStarBySimpson(d, l, nu), 1e-10)
            << d << " " << ratio << " " << nu;
      }
    }
  }
}

// A point gauge at the centre reads (sigma_t + 3 nu sigma_t)/E: A* -> 1 + 3 nu (the next term
// is of order (L/D)^2, here 4e-10, times a few).
TEST(AStar, TendsToOnePlusThreeNuForAShortGauge) {
  EXPECT_NEAR(AStar(0.05, 1e-6, 0.25), 1.75, 1e-8);
}

// A UCT curve with known answers: E = 50 GPa, nu = 0.25, a crack-closure toe
// 2e-4 (1 - exp(-sigma / 5 MPa)), dilatancy -a (sigma - 60 MPa)^2 on the lateral strain from
// crack initiation at 60 MPa, with a = (1 - 2 nu) / (4 E (120 - 60) MPa) so that the volumetric
// strain reverses at 120 MPa (d eps_v / d sigma = (1 - 2 nu)/E - 4 a (sigma - CI) = 0); peak
// 150 MPa.
struct Uct {
  std::vector<double> force, axial, lateral;
  static constexpr double kE = 50e9, kNu = 0.25, kCi = 60e6, kCd = 120e6, kPeak = 150e6;
  static constexpr double kToe = 2e-4, kToeStress = 5e6;
  static constexpr double kArea = std::numbers::pi * 0.025 * 0.025;  // D 50 mm
  Uct() {
    const double a = (1 - 2 * kNu) / (4 * kE * (kCd - kCi));
    for (int i = 0; i <= 3000; ++i) {
      const double s = kPeak * i / 3000.0;
      force.push_back(s * kArea);
      axial.push_back(s / kE + kToe * (1 - std::exp(-s / kToeStress)));
      lateral.push_back(-kNu * s / kE - (s > kCi ? a * (s - kCi) * (s - kCi) : 0.0));
    }
    for (int i = 1; i <= 50; ++i) {  // post-peak drop
      force.push_back(kPeak * (1 - 0.01 * i) * kArea);
      axial.push_back(axial.back() + 1e-5);
      lateral.push_back(lateral.back() - 2e-5);
    }
  }
};

TEST(Uct, RecoversModuliPoissonAndCrackStresses) {
  const Uct u;
  StaticAnalysis analysis;
  analysis.linear_range = {0.2, 0.4};  // 30-60 MPa: closed cracks, no dilatancy yet
  const UctResult r = AnalyseUct(u.force, u.axial, u.lateral, Uct::kArea, analysis);
  EXPECT_NEAR(r.peak_stress, Uct::kPeak, 1e-3 * Uct::kPeak);
  EXPECT_NEAR(r.tangent_modulus / Uct::kE, 1.0, 1e-3);
  EXPECT_NEAR(r.average_modulus / Uct::kE, 1.0, 1e-3);
  // Secant to 75 MPa includes the closed toe: 75 MPa / (1.5e-3 + 2e-4 (1 - e^-15)).
  EXPECT_NEAR(r.secant_modulus / (75e6 / (75e6 / Uct::kE + Uct::kToe * (1 - std::exp(-15.0)))), 1.0,
              1e-3);
  EXPECT_NEAR(r.poisson_ratio, Uct::kNu, 1e-3);
  ASSERT_TRUE(r.crack_damage_stress.has_value());
  EXPECT_NEAR(*r.crack_damage_stress / Uct::kCd, 1.0, 0.005);
  ASSERT_TRUE(r.crack_initiation_stress.has_value());
  // The departure is quadratic, so a 2e-7 threshold finds it sqrt(2e-7 / 2a) = 1.55 MPa late.
  EXPECT_NEAR(*r.crack_initiation_stress / Uct::kCi, 1.0, 0.04);
  EXPECT_GT(*r.crack_initiation_stress, Uct::kCi);
}

TEST(Uct, NoReversalMeansNoCrackDamageStress) {
  Uct u;
  for (std::size_t i = 0; i < u.lateral.size(); ++i) u.lateral[i] = -0.25 * u.axial[i];
  StaticAnalysis analysis;
  const UctResult r = AnalyseUct(u.force, u.axial, u.lateral, Uct::kArea, analysis);
  EXPECT_FALSE(r.crack_damage_stress.has_value());
  EXPECT_FALSE(r.notes.empty());
}

// A BDT whose centre gauge reads exactly eps = sigma_t A* / E_t for E_t = 10 GPa: the analysis
// returns E_t and nu_t = E_t nu_c / E_c (3.5).
TEST(Bdt, RecoversTensileModulusAndPoissonRatio) {
  const double d = 0.05, t = 0.025, l = 0.005, et = 10e9;
  const CompressiveProperties c{50e9, 0.25};
  std::vector<double> force, strain;
  for (int i = 0; i <= 500; ++i) {
    const double p = 40e3 * i / 500.0;
    const double st = 2 * p / (std::numbers::pi * d * t);
    force.push_back(p);
    strain.push_back(st * AStar(d, l, c.poisson_ratio) / et);
  }
  const BdtResult r = AnalyseBdt(force, strain, d, t, l, c, StaticAnalysis{});
  EXPECT_NEAR(r.tensile_strength, 2 * 40e3 / (std::numbers::pi * d * t), 1.0);
  ASSERT_TRUE(r.tensile_modulus.has_value());
  EXPECT_NEAR(*r.tensile_modulus / et, 1.0, 1e-9);
  EXPECT_NEAR(*r.tensile_poisson_ratio, et * 0.25 / 50e9, 1e-12);
}

TEST(StaticConfig, ReadsFilesWithUnitsAndSigns) {
  testing::TempDir dir;
  const Uct u;
  std::vector<double> kn, micro_axial, micro_lateral;
  for (std::size_t i = 0; i < u.force.size(); ++i) {
    kn.push_back(-u.force[i] * 1e-3);  // tension-positive file, kN and microstrain
    micro_axial.push_back(-u.axial[i] * 1e6);
    micro_lateral.push_back(-u.lateral[i] * 1e6);
  }
  const std::vector<core::CsvOutColumn> cols = {
      {"force_kN", kn}, {"axial", micro_axial}, {"lateral", micro_lateral}};
  core::WriteCsv(dir / "uct.csv", cols);
  std::ofstream(dir / "uct.toml")
      << "[specimen]\ndiameter = 0.05\nlength = 0.1\n[data]\nfile = \"uct.csv\"\n"
      << "force_column = \"force_kN\"\nforce_scale = 1000\naxial_strain_column = \"axial\"\n"
      << "lateral_strain_column = \"lateral\"\nstrain_scale = 1e-6\ncompression_positive = false\n"
      << "[analysis]\nlinear_range = [0.2, 0.4]\n";
  const UctResult r = AnalyseUct(core::LoadConfig<StaticConfig>(dir / "uct.toml"));
  EXPECT_NEAR(r.peak_stress / Uct::kPeak, 1.0, 1e-6);
  EXPECT_NEAR(r.tangent_modulus / Uct::kE, 1.0, 1e-3);
  EXPECT_NEAR(r.poisson_ratio, Uct::kNu, 1e-3);
}

TEST(StaticConfig, BadInputsAreNamed) {
  testing::TempDir dir;
  std::ofstream(dir / "d.csv") << "force_N,horizontal_strain\n0,0\n1,1e-6\n";
  std::ofstream(dir / "bdt.toml") << "[specimen]\ndiameter = 0.05\n[data]\nfile = \"d.csv\"\n"
                                  << "[analysis]\nlinear_range = [0.6, 0.3]\n";
  try {
    core::LoadConfig<StaticConfig>(dir / "bdt.toml");
    FAIL() << "expected an InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("an increasing pair"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "bdt.toml") << "[specimen]\ndiameter = 0.05\n[data]\nfile = \"d.csv\"\n";
  try {
    AnalyseBdt(core::LoadConfig<StaticConfig>(dir / "bdt.toml"));
    FAIL() << "expected an InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("specimen.thickness"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rocklab::shpb
