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
    EXPECT_LE(PochhammerResidual(x, v - 1e-5, 0.3) * PochhammerResidual(x, v + 1e-5, 0.3), 0.0) << x;
  }
}

}  // namespace
}  // namespace rocklab::shpb
