#include "dic/bspline.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rocklab::dic {
namespace {

// A cubic spline reproduces polynomials of degree 3 exactly (Unser 1999); the mirror boundary
// disturbs that only near the edges (the error decays as |z|^d = 0.268^d), so the check is on
// points at least 16 px inside.
TEST(BSpline3, ReproducesCubicPolynomialsInside) {
  Image img;
  img.width = 64;
  img.height = 48;
  const auto f = [](double x, double y) { return 10 + 2 * x - 0.5 * y + 0.03 * x * y + 0.002 * x * x * x - 0.001 * y * y * y; };
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) img.pixels.push_back(static_cast<float>(f(x, y)));
  }
  // float storage rounds the samples: compare against the spline of the rounded values' size.
  const BSpline3 s(img);
  for (double y = 16; y <= 31; y += 0.37) {
    for (double x = 16; x <= 47; x += 0.41) {
      double gx = 0, gy = 0;
      const double v = s.ValueGradient(x, y, gx, gy);
      EXPECT_NEAR(v, f(x, y), 2e-4) << x << "," << y;
      EXPECT_NEAR(gx, 2 + 0.03 * y + 0.006 * x * x, 2e-4);
      EXPECT_NEAR(gy, -0.5 + 0.03 * x - 0.003 * y * y, 2e-4);
    }
  }
}

TEST(BSpline3, InterpolatesEveryPixel) {
  Image img;
  img.width = 9;
  img.height = 7;
  for (int i = 0; i < 63; ++i) img.pixels.push_back(static_cast<float>((i * 37) % 11));
  const BSpline3 s(img);
  for (int y = 0; y < 7; ++y) {
    for (int x = 0; x < 9; ++x) EXPECT_NEAR(s.Value(x, y), img.at(x, y), 1e-9);
  }
}

}  // namespace
}  // namespace rocklab::dic
