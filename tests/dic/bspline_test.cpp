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
  const auto f = [](double x, double y) {
    return 10 + 2 * x - 0.5 * y + 0.03 * x * y + 0.002 * x * x * x - 0.001 * y * y * y;
  };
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

namespace rocklab::dic {
namespace {

// The quintic reproduces polynomials of degree 5 inside, and interpolates every pixel.
TEST(BSpline5, ReproducesQuinticPolynomialsAndInterpolates) {
  Image img;
  img.width = 72;
  img.height = 64;
  const auto f = [](double x, double y) {
    const double a = (x - 36) / 36, b = (y - 32) / 32;
    return 100 + 20 * a - 10 * b + 5 * a * a * a * b * b + 3 * std::pow(a, 5) - 2 * std::pow(b, 4);
  };
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) img.pixels.push_back(static_cast<float>(f(x, y)));
  }
  const BSpline5 s(img);
  for (double y = 24; y <= 40; y += 0.53) {
    for (double x = 24; x <= 48; x += 0.47) {
      double gx = 0, gy = 0;
      EXPECT_NEAR(s.ValueGradient(x, y, gx, gy), f(x, y), 5e-5);
      const double h = 1e-4;
      EXPECT_NEAR(gx, (f(x + h, y) - f(x - h, y)) / (2 * h), 5e-5);
      EXPECT_NEAR(gy, (f(x, y + h) - f(x, y - h)) / (2 * h), 5e-5);
    }
  }
  for (int y = 0; y < img.height; y += 7) {
    for (int x = 0; x < img.width; x += 5) EXPECT_NEAR(s.Value(x, y), img.at(x, y), 1e-6);
  }
}

}  // namespace
}  // namespace rocklab::dic

namespace rocklab::dic {
namespace {

// Keys' cubic convolution (a = -0.5) reproduces quadratics, bilinear interpolation linear
// functions (Keys, IEEE Trans. ASSP 29, 1981); both pass through every pixel.
TEST(Bicubic, ReproducesQuadraticsAndInterpolates) {
  Image img;
  img.width = 40;
  img.height = 30;
  const auto f = [](double x, double y) {
    return 50 + 3 * x - 2 * y + 0.05 * x * x + 0.02 * x * y - 0.03 * y * y;
  };
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) img.pixels.push_back(static_cast<float>(f(x, y)));
  }
  const Bicubic s(img);
  for (double y = 3; y <= 25; y += 0.61) {
    for (double x = 3; x <= 35; x += 0.53) {
      double gx = 0, gy = 0;
      EXPECT_NEAR(s.ValueGradient(x, y, gx, gy), f(x, y), 2e-4);
      EXPECT_NEAR(s.Value(x, y), f(x, y), 2e-4);
    }
  }
  for (int y = 0; y < img.height; y += 3) {
    for (int x = 0; x < img.width; x += 4) EXPECT_NEAR(s.Value(x, y), img.at(x, y), 1e-9);
  }
}

TEST(Bilinear, ReproducesLinearFunctionsAndTheirGradient) {
  Image img;
  img.width = 20;
  img.height = 10;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) img.pixels.push_back(static_cast<float>(7 + 2 * x - 3 * y));
  }
  const Bilinear s(img);
  double gx = 0, gy = 0;
  EXPECT_NEAR(s.ValueGradient(5.3, 4.7, gx, gy), 7 + 2 * 5.3 - 3 * 4.7, 1e-9);
  EXPECT_NEAR(gx, 2.0, 1e-9);
  EXPECT_NEAR(gy, -3.0, 1e-9);
}

}  // namespace
}  // namespace rocklab::dic
