#include "dic/icgn.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dic/speckle.hpp"
#include "dic/strain.hpp"

namespace rocklab::dic {
namespace {

struct Points {
  double mean_u = 0, mean_v = 0, mean_ux = 0, mean_vy = 0, mean_uy = 0, mean_vx = 0;
  int failed = 0;
  int n = 0;
  int cols = 0, rows = 0;
  std::vector<double> u, v;  // measured displacements on the grid
  std::vector<std::uint8_t> valid;
};

// Matches a grid of subsets (step 12, 24 px from the edges) of `ref` in `def`, starting from
// the true displacement rounded to whole pixels, and averages the errors against the truth.
template <class Spline = BSpline3>
Points MatchGrid(const Image& ref, const Image& def, const DisplacementField& truth,
                 const IcgnOptions& o) {
  const Spline rs(ref), ds(def);
  const ReferenceFrame frame(ref, rs);
  ReferenceSubset subset(frame, o);
  Points p;
  for (int y = 24; y < ref.height - 24; y += 12) {
    ++p.rows;
    p.cols = 0;
    for (int x = 24; x < ref.width - 24; x += 12) {
      ++p.cols;
      subset.Reset(x, y);
      const auto u = truth(x, y);
      Warp guess;
      guess.u = std::round(u[0]);
      guess.v = std::round(u[1]);
      const IcgnResult r = subset.Match(ds, guess);
      p.u.push_back(r.warp.u);
      p.v.push_back(r.warp.v);
      p.valid.push_back(r.status == PointStatus::kOk);
      if (r.status != PointStatus::kOk) {
        ++p.failed;
        continue;
      }
      p.mean_u += r.warp.u - u[0];
      p.mean_v += r.warp.v - u[1];
      p.mean_ux += r.warp.ux;
      p.mean_uy += r.warp.uy;
      p.mean_vx += r.warp.vx;
      p.mean_vy += r.warp.vy;
      ++p.n;
    }
  }
  for (double* v : {&p.mean_u, &p.mean_v, &p.mean_ux, &p.mean_uy, &p.mean_vx, &p.mean_vy})
    *v /= p.n;
  return p;
}

SpeckleOptions Options() {
  SpeckleOptions o;
  o.width = 160;
  o.height = 160;
  return o;
}

// A 12-bit camera's frames (in 16-bit words): rounding to 4096 levels instead of 256 takes the
// fixed-pattern quantisation error, which dominates an 8-bit quintic match, out of the way.
SpeckleOptions TwelveBit() {
  SpeckleOptions o = Options();
  o.bit_depth = 16;
  o.full_scale = 4095.0;
  return o;
}

// Issue 4: translation bias under 0.002 px at every sub-pixel shift from 0 to 1 px with B-spline
// interpolation and no noise (the pattern is rendered exactly at each shift).
TEST(Icgn, TranslationBiasBelowTwoThousandthsOfAPixel) {
  const SpecklePattern pattern(Options());
  const Image ref = pattern.Render(Translation(0, 0));
  IcgnOptions o;
  for (int k = 0; k <= 10; ++k) {
    const double s = 0.1 * k;
    const auto truth = Translation(s, 0.5 * s);
    const Points p = MatchGrid(ref, pattern.Render(truth, 1), truth, o);
    EXPECT_EQ(p.failed, 0);
    EXPECT_LT(std::abs(p.mean_u), 0.002) << "shift " << s;
    EXPECT_LT(std::abs(p.mean_v), 0.002) << "shift " << s;
  }
}

// Homogeneous strain: 0.1 % within 5 microstrain and 1 % within 50 (issue 4), as the strain of the
// local least-squares fit (window of 9 x 9 points) averaged over the grid, with the quintic
// spline on 12-bit frames (the cubic on 8-bit frames leaves 7.5 microstrain at 0.1 %). The exact
// Green-Lagrange strain of u = (e x, -0.3 e y) is e + e^2/2 and -0.3 e + (0.3 e)^2/2.
TEST(Icgn, HomogeneousStrainRecovered) {
  const SpecklePattern pattern(TwelveBit());
  const Image ref = pattern.Render(Translation(0, 0));
  for (auto [e, tol] : {std::pair{1e-3, 5e-6}, std::pair{1e-2, 50e-6}}) {
    const auto truth = HomogeneousStrain(e, -0.3 * e, 0.0, 80, 80);
    const Points p = MatchGrid<BSpline5>(ref, pattern.Render(truth, 2), truth, IcgnOptions{});
    EXPECT_EQ(p.failed, 0);
    const StrainField s = LocalStrain(p.cols, p.rows, 12.0, p.u, p.v, p.valid, 4);
    double exx = 0, eyy = 0, exy = 0;
    for (std::size_t k = 0; k < s.exx.size(); ++k) {
      exx += s.exx[k];
      eyy += s.eyy[k];
      exy += s.exy[k];
    }
    const double n = static_cast<double>(s.exx.size());
    EXPECT_NEAR(exx / n, e + 0.5 * e * e, tol);
    EXPECT_NEAR(eyy / n, -0.3 * e + 0.5 * 0.09 * e * e, tol);
    EXPECT_NEAR(exy / n, 0.0, tol);
  }
}

// The quintic spline's translation bias on 12-bit frames: the benchmark target of
// 0.0005 px (measured 0.00004 px on 16-bit frames, 0.0006 on 8-bit ones).
TEST(Icgn, QuinticTranslationBiasBelowFiveTenThousandthsOfAPixel) {
  const SpecklePattern pattern(TwelveBit());
  const Image ref = pattern.Render(Translation(0, 0));
  for (int k = 0; k <= 10; ++k) {
    const double s = 0.1 * k;
    const auto truth = Translation(s, 0.5 * s);
    const Points p = MatchGrid<BSpline5>(ref, pattern.Render(truth, 1), truth, IcgnOptions{});
    EXPECT_EQ(p.failed, 0);
    EXPECT_LT(std::abs(p.mean_u), 0.0005) << "shift " << s;
    EXPECT_LT(std::abs(p.mean_v), 0.0005) << "shift " << s;
  }
}

TEST(Icgn, UntexturedSubsetIsFlagged) {
  Image flat;
  flat.width = flat.height = 64;
  flat.pixels.assign(64 * 64, 100.0f);
  const BSpline3 s(flat);
  const ReferenceFrame frame(flat, s);
  ReferenceSubset subset(frame, IcgnOptions{});
  subset.Reset(32, 32);
  EXPECT_EQ(subset.status(), PointStatus::kUntextured);
  EXPECT_EQ(subset.Match(s, Warp{}).status, PointStatus::kUntextured);
}

TEST(Icgn, SubsetOutsideTheImageIsFlagged) {
  const SpecklePattern pattern(Options());
  const Image ref = pattern.Render(Translation(0, 0));
  const BSpline3 s(ref);
  const ReferenceFrame frame(ref, s);
  ReferenceSubset subset(frame, IcgnOptions{});
  subset.Reset(5, 80);
  EXPECT_EQ(subset.status(), PointStatus::kOutsideImage);
  subset.Reset(20, 80);
  ReferenceSubset& inside = subset;
  Warp far;
  far.u = -15;  // the matched subset would start left of the image
  EXPECT_EQ(inside.Match(s, far).status, PointStatus::kOutsideImage);
}

}  // namespace
}  // namespace rocklab::dic

namespace rocklab::dic {
namespace {

// The three strain measures against their definitions: a uniaxial stretch lambda gives
// (lambda^2 - 1) / 2, lambda - 1 and ln(lambda); a rigid rotation is no strain but in the
// small-strain measure (cos(theta) - 1 on the diagonal); a stretch along axes turned by theta,
// F = Q diag(lambda, 1) Q^T, reads E_log = Q diag(ln lambda, 0) Q^T (Hencky: ln of the stretch U).
TEST(StrainMeasure, DefinitionsOnStretchRotationAndRotatedStretch) {
  const double l = 1.1;
  auto e = StrainOf(l - 1, 0, 0, 0, StrainMeasure::kGreenLagrange);
  EXPECT_NEAR(e[0], 0.5 * (l * l - 1), 1e-15);
  EXPECT_NEAR(StrainOf(l - 1, 0, 0, 0, StrainMeasure::kEngineering)[0], l - 1, 1e-15);
  e = StrainOf(l - 1, 0, 0, 0, StrainMeasure::kLogarithmic);
  EXPECT_NEAR(e[0], std::log(l), 1e-12);
  EXPECT_NEAR(e[1], 0.0, 1e-12);
  const double t = 0.2, c = std::cos(t),
               s = std::sin(t);  // F = R: ux = c - 1, uy = -s, vx = s, vy = c - 1
  for (StrainMeasure m : {StrainMeasure::kGreenLagrange, StrainMeasure::kLogarithmic}) {
    e = StrainOf(c - 1, -s, s, c - 1, m);
    EXPECT_NEAR(std::abs(e[0]) + std::abs(e[1]) + std::abs(e[2]), 0.0, 1e-12);
  }
  EXPECT_NEAR(StrainOf(c - 1, -s, s, c - 1, StrainMeasure::kEngineering)[0], c - 1, 1e-15);
  // F = Q diag(l, 1) Q^T (a stretch along axes at angle t, no rotation): E_log = Q diag(ln l, 0)
  // Q^T.
  const double f11 = c * c * l + s * s, f22 = s * s * l + c * c, f12 = c * s * (l - 1);
  e = StrainOf(f11 - 1, f12, f12, f22 - 1, StrainMeasure::kLogarithmic);
  EXPECT_NEAR(e[0], c * c * std::log(l), 1e-12);
  EXPECT_NEAR(e[1], s * s * std::log(l), 1e-12);
  EXPECT_NEAR(e[2], c * s * std::log(l), 1e-12);
  // Equal stretches (the near-degenerate branch): ln(l) on the diagonal.
  e = StrainOf(l - 1, 0, 0, l - 1, StrainMeasure::kLogarithmic);
  EXPECT_NEAR(e[0], std::log(l), 1e-9);
  EXPECT_NEAR(e[1], std::log(l), 1e-9);
}

}  // namespace
}  // namespace rocklab::dic
