#include "dic/speckle.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rocklab::dic {
namespace {

// Strains of a displacement field by central differences (h = 0.01 px).
std::array<double, 3> Strains(const DisplacementField& u, double x, double y) {
  const double h = 0.01;
  const auto xp = u(x + h, y), xm = u(x - h, y), yp = u(x, y + h), ym = u(x, y - h);
  return {(xp[0] - xm[0]) / (2 * h), (yp[1] - ym[1]) / (2 * h),
          0.5 * ((yp[0] - ym[0]) + (xp[1] - xm[1])) / (2 * h)};
}

// The disc field against the closed-form stresses of the Brazilian test on the horizontal
// diameter (Timoshenko & Goodier section 41; Hondros 1959 for point loads), with
// sigma_t = 2P/(pi D):
//   sigma_xx(x, 0) = sigma_t [(D^2 - 4x^2) / (D^2 + 4x^2)]^2,
//   sigma_yy(x, 0) = -sigma_t [4 D^4 / (D^2 + 4x^2)^2 - 1],
// and plane-stress Hooke: eps_xx = (sigma_xx - nu sigma_yy)/E, eps_yy = (sigma_yy - nu sigma_xx)/E.
// The field was derived from the Flamant displacements, so this checks the derivation, the
// superposition and the sign conventions independently.
TEST(Speckle, BrazilianDiscFieldMatchesTheClosedFormStresses) {
  const double R = 100, D = 2 * R, eps = 1e-3, nu = 0.25;
  const DisplacementField u = BrazilianDisc(128, 128, R, eps, nu);
  const auto centre = u(128, 128);
  EXPECT_NEAR(centre[0], 0.0, 1e-12);
  EXPECT_NEAR(centre[1], 0.0, 1e-12);
  for (const double x : {0.0, 20.0, 45.0, -60.0, 80.0}) {
    const double a = (D * D - 4 * x * x) / (D * D + 4 * x * x);
    const double sxx = eps * a * a;
    const double syy = -eps * (4 * D * D * D * D / ((D * D + 4 * x * x) * (D * D + 4 * x * x)) - 1);
    const auto e = Strains(u, 128 + x, 128);
    EXPECT_NEAR(e[0], sxx - nu * syy, 1e-8) << "x = " << x;
    EXPECT_NEAR(e[1], syy - nu * sxx, 1e-8) << "x = " << x;
    EXPECT_NEAR(e[2], 0.0, 1e-8) << "x = " << x;  // the horizontal diameter is a symmetry line
  }
  // On the loaded (vertical) diameter sigma_xx = sigma_t everywhere, the uniform tension that
  // splits the disc; plane stress gives sigma_xx / E = (eps_xx + nu eps_yy) / (1 - nu^2).
  for (const double y : {-70.0, -30.0, 10.0, 50.0}) {
    const auto e = Strains(u, 128, 128 + y);
    EXPECT_NEAR((e[0] + nu * e[1]) / (1 - nu * nu), eps, 1e-8) << "y = " << y;
  }
}

// The crack moves the material on either side by half the opening and leaves a dark gap.
TEST(Speckle, CrackOpensAGapBetweenDisplacedFaces) {
  SpeckleOptions o;
  o.width = o.height = 64;
  o.supersample = 2;
  const SpecklePattern pattern(o);
  CrackOpening crack;
  crack.x = 32.0;
  crack.y0 = 0.0;
  crack.y1 = 64.0;
  crack.opening = 4.0;
  crack.intensity = 0.0;
  const Image split = pattern.Render(Translation(0, 0), 0, &crack);
  // Left of the gap the pattern is shifted by -2 px, right of it by +2 px (exact rendering).
  const Image left = pattern.Render(Translation(-2, 0));
  const Image right = pattern.Render(Translation(2, 0));
  for (int y = 2; y < 62; y += 7) {
    EXPECT_EQ(split.at(20, y), left.at(20, y));
    EXPECT_EQ(split.at(44, y), right.at(44, y));
    EXPECT_EQ(split.at(32, y), 0.0f);  // inside the gap
  }
  EXPECT_EQ(crack.Jump(31.9, 10), -2.0);
  EXPECT_EQ(crack.Jump(32.1, 10), 2.0);
}

}  // namespace
}  // namespace rocklab::dic
