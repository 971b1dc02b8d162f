#include "shpb/pochhammer_chree.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rocklab::shpb {
namespace {

// Bancroft (1941), "The velocity of longitudinal waves in cylindrical bars", Phys. Rev. 59:588,
// first mode for nu = 0.29: c_p / c0 at f a / c0 = 0.05 ... 0.25 (a the bar radius).
TEST(PochhammerChree, MatchesBancroftTable) {
  const PhaseVelocityTable table(0.29);
  const double x[] = {0.05, 0.10, 0.15, 0.20, 0.25};
  const double bancroft[] = {0.99788, 0.99095, 0.97705, 0.95038, 0.89440};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(table(x[i]), bancroft[i], 1e-4) << "f a / c0 = " << x[i];
}

// Rayleigh's long-wave limit: c_p / c0 = 1 - nu^2 pi^2 (a / Lambda)^2, a / Lambda = f a / c_p.
TEST(PochhammerChree, ApproachesRayleighAtLowFrequency) {
  for (double nu : {0.25, 0.29, 0.33}) {
    const PhaseVelocityTable table(nu);
    const double x = 0.01;
    EXPECT_NEAR(table(x), 1.0 - nu * nu * std::numbers::pi * std::numbers::pi * x * x, 2e-6) << nu;
  }
}

// At short wavelengths the first mode tends to the Rayleigh surface-wave speed, here from
// Viktorov's approximation c_R / c_S = (0.87 + 1.12 nu) / (1 + nu).
TEST(PochhammerChree, TendsToRayleighSurfaceWaveSpeed) {
  const double nu = 0.29;
  const PhaseVelocityTable table(nu);
  const double cs = 1.0 / std::sqrt(2.0 * (1.0 + nu));
  const double cr = cs * (0.87 + 1.12 * nu) / (1.0 + nu);
  EXPECT_NEAR(table(3.9), cr, 0.005);
  EXPECT_NEAR(table(10.0), table(table.x_max()), 1e-12);  // held beyond the table
}

TEST(PochhammerChree, TableValuesAreRootsOfTheFrequencyEquation) {
  const PhaseVelocityTable table(0.3);
  for (double x : {0.1, 0.3, 0.6, 1.0}) {
    const double v = table(x);
    // A sign change within 1e-5 around the interpolated root.
    EXPECT_LE(PochhammerResidual(x, v - 1e-5, 0.3) * PochhammerResidual(x, v + 1e-5, 0.3), 0.0)
        << x;
  }
}

// The amplitude factors' long-wave limit, from the mode shape's series to (k a)^2:
// eps_z(r) ~ (1 + C) - (p^2 + C q^2) r^2 / 4 with C -> 2 nu / (1 - nu), so the mean over the
// section is the surface's times 1 + nu (k a)^2 / 4; and M2 -> 1 (uniaxial stress).
TEST(PochhammerChree, ModeFactorsLongWaveLimit) {
  for (double nu : {0.25, 0.29, 0.33}) {
    const PhaseVelocityTable table(nu);
    const double x = 0.02;
    const double ka = 2.0 * std::numbers::pi * x / table(x);
    const ModeFactors m = PochhammerFactors(x, table(x), nu);
    EXPECT_NEAR(m.mean_per_surface - 1.0, nu * ka * ka / 4.0, 0.02 * nu * ka * ka / 4.0) << nu;
    EXPECT_NEAR(m.stress_per_strain, 1.0, 2e-3) << nu;
  }
}

// The closed forms of M1 and M2 against Simpson quadrature of the mode's strain and stress over
// the section (2 integral_0^1 f r dr), and the node of the surface strain where M1 diverges
// (between f a / c0 = 0.25 and 0.30 for nu = 0.29), which the force cutoff stays below.
TEST(PochhammerChree, ModeFactorsAreTheSectionMeans) {
  const double nu = 0.29;
  const PhaseVelocityTable table(nu);
  for (double x : {0.08, 0.16, 0.22}) {
    const double v = table(x);
    const int n = 400;
    double strain = 0.0, stress = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double r = static_cast<double>(i) / n;
      const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
      const ModeSection s = PochhammerSection(x, v, nu, r);
      strain += w * s.strain * r;
      stress += w * s.stress * r;
    }
    strain *= 2.0 / (3.0 * n);
    stress *= 2.0 / (3.0 * n);
    const ModeFactors m = PochhammerFactors(x, v, nu);
    EXPECT_NEAR(PochhammerSection(x, v, nu, 1.0).strain, 1.0, 1e-12);
    EXPECT_NEAR(strain, m.mean_per_surface, 1e-8 * m.mean_per_surface) << x;
    EXPECT_NEAR(stress / strain, m.stress_per_strain, 1e-8) << x;
  }
  EXPECT_GT(PochhammerFactors(0.25, table(0.25), nu).mean_per_surface, 1.5);
  EXPECT_LT(PochhammerFactors(0.30, table(0.30), nu).mean_per_surface, 0.0);
  EXPECT_GT(table.force_cutoff(), 0.2);
  EXPECT_LT(table.force_cutoff(), 0.25);
  EXPECT_NEAR(table.ForceFactor(table.force_cutoff()), PhaseVelocityTable::kMaxForceFactor, 0.01);
  EXPECT_EQ(table.ForceFactor(1.0), table.ForceFactor(table.force_cutoff()));
}

}  // namespace
}  // namespace rocklab::shpb
