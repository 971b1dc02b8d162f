#include "dic/bspline.hpp"

#include <cmath>
#include <initializer_list>

namespace rocklab::dic {

namespace {

constexpr double kPole = -0.26794919243112270;  // sqrt(3) - 2

// One causal/anti-causal pass of the B-spline prefilter for pole z, mirror boundaries.
void PrefilterPole(double* c, int n, int stride, double z) {
  // Causal initialisation, exact for the mirror extension of period 2n - 2 (Unser 1999):
  // c+[0] = (c[0] + z^(n-1) c[n-1] + sum_{k=1}^{n-2} (z^k + z^(2n-2-k)) c[k]) / (1 - z^(2n-2)).
  const double z2n = std::pow(z, 2 * n - 2);
  double zk = z;
  double zr = z2n / z;
  double sum = c[0] + std::pow(z, n - 1) * c[(n - 1) * stride];
  for (int k = 1; k <= n - 2; ++k) {
    sum += (zk + zr) * c[k * stride];
    zk *= z;
    zr /= z;
  }
  c[0] = sum / (1 - z2n);
  for (int i = 1; i < n; ++i) c[i * stride] += z * c[(i - 1) * stride];
  // Anti-causal initialisation for mirror boundaries.
  c[(n - 1) * stride] = (z / (z * z - 1)) * (c[(n - 1) * stride] + z * c[(n - 2) * stride]);
  for (int i = n - 2; i >= 0; --i) c[i * stride] = z * (c[(i + 1) * stride] - c[i * stride]);
}

// In-place B-spline prefilter of one line: gain prod (1 - z)(1 - 1/z), then each pole.
void Prefilter(double* c, int n, int stride, std::initializer_list<double> poles) {
  if (n == 1) return;
  double lambda = 1.0;
  for (double z : poles) lambda *= (1 - z) * (1 - 1 / z);
  for (int i = 0; i < n; ++i) c[i * stride] *= lambda;
  for (double z : poles) PrefilterPole(c, n, stride, z);
}

constexpr double kPole5a = -0.43057534709997379;
constexpr double kPole5b = -0.043096288203264652;

// Centred quartic B-spline, piecewise (no powers).
double Beta4(double s) {
  s = std::abs(s);
  const double s2 = s * s;
  if (s < 0.5) return 115.0 / 192.0 - 0.625 * s2 + 0.25 * s2 * s2;
  if (s < 1.5) return 55.0 / 96.0 + (5.0 / 24.0) * s - 1.25 * s2 + (5.0 / 6.0) * s2 * s - s2 * s2 / 6.0;
  if (s < 2.5) {
    const double t = 2.5 - s;
    const double t2 = t * t;
    return t2 * t2 / 24.0;
  }
  return 0.0;
}

// Quintic weights for taps floor(x) - 2 .. floor(x) + 3 (Thevenaz, Blu & Unser 2000).
void Weights5Value(double t, double w[6]) {
  double u = t;
  double u2 = u * u;
  w[5] = (1.0 / 120.0) * u * u2 * u2;
  u2 -= u;
  const double u4 = u2 * u2;
  u -= 0.5;
  const double q = u2 * (u2 - 3.0);
  w[0] = (1.0 / 24.0) * (1.0 / 5.0 + u2 + u4) - w[5];
  double t0 = (1.0 / 24.0) * (u2 * (u2 - 5.0) + 46.0 / 5.0);
  double t1 = (-1.0 / 12.0) * u * (q + 4.0);
  w[2] = t0 + t1;
  w[3] = t0 - t1;
  t0 = (1.0 / 16.0) * (9.0 / 5.0 - q);
  t1 = (1.0 / 24.0) * u * (u4 - u2 - 5.0);
  w[1] = t0 + t1;
  w[4] = t0 - t1;
}

// The same weights and the derivative weights beta4(s + 1/2) - beta4(s - 1/2).
void Weights5(double t, double w[6], double d[6]) {
  Weights5Value(t, w);
  for (int i = 0; i < 6; ++i) {
    const double s = t + 2.0 - i;  // x - tap
    d[i] = Beta4(s + 0.5) - Beta4(s - 0.5);
  }
}

int Mirror(int i, int n) {
  if (n == 1) return 0;
  const int period = 2 * n - 2;
  i = std::abs(i) % period;
  return i < n ? i : period - i;
}

// Cubic B-spline weights for fractional offset t in [0, 1) at taps -1, 0, 1, 2.
void WeightsValue(double t, double w[4]) {
  const double t2 = t * t, t3 = t2 * t;
  const double s = 1 - t;
  w[0] = s * s * s / 6;
  w[1] = (4 - 6 * t2 + 3 * t3) / 6;
  w[2] = (1 + 3 * t + 3 * t2 - 3 * t3) / 6;
  w[3] = t3 / 6;
}

// The same weights and their derivatives.
void Weights(double t, double w[4], double d[4]) {
  WeightsValue(t, w);
  const double t2 = t * t;
  const double s = 1 - t;
  d[0] = -s * s / 2;
  d[1] = (-4 * t + 3 * t2) / 2;
  d[2] = (1 + 2 * t - 3 * t2) / 2;
  d[3] = t2 / 2;
}

// The image's spline coefficients: every row, then every column, prefiltered.
std::vector<double> Coefficients(const Image& image, std::initializer_list<double> poles) {
  std::vector<double> c(image.pixels.begin(), image.pixels.end());
  for (int y = 0; y < image.height; ++y) Prefilter(c.data() + static_cast<std::size_t>(y) * image.width, image.width, 1, poles);
  for (int x = 0; x < image.width; ++x) Prefilter(c.data() + x, image.height, image.width, poles);
  return c;
}

// Value and gradient from kTaps x kTaps coefficients starting at (ix0, iy0) with separable
// weights w and derivative weights d; mirrored indices only near the border.
template <int kTaps>
double Evaluate(const std::vector<double>& coef, int width, int height, int ix0, int iy0, const double* wx,
                const double* dx, const double* wy, const double* dy, double& gx, double& gy) {
  double v = 0;
  gx = 0;
  gy = 0;
  const bool inside = ix0 >= 0 && iy0 >= 0 && ix0 + kTaps <= width && iy0 + kTaps <= height;
  for (int j = 0; j < kTaps; ++j) {
    double row_v = 0, row_d = 0;
    if (inside) {
      const double* c = coef.data() + static_cast<std::size_t>(iy0 + j) * width + ix0;
      for (int i = 0; i < kTaps; ++i) {
        row_v += wx[i] * c[i];
        row_d += dx[i] * c[i];
      }
    } else {
      const std::size_t row = static_cast<std::size_t>(Mirror(iy0 + j, height)) * width;
      for (int i = 0; i < kTaps; ++i) {
        const double c = coef[row + static_cast<std::size_t>(Mirror(ix0 + i, width))];
        row_v += wx[i] * c;
        row_d += dx[i] * c;
      }
    }
    v += wy[j] * row_v;
    gx += wy[j] * row_d;
    gy += dy[j] * row_v;
  }
  return v;
}

// Keys' cubic convolution kernel with a = -0.5 and its derivative.
double Keys(double s) {
  const double a = -0.5, x = std::abs(s);
  if (x <= 1) return ((a + 2) * x - (a + 3)) * x * x + 1;
  if (x < 2) return ((a * x - 5 * a) * x + 8 * a) * x - 4 * a;
  return 0.0;
}
double KeysDerivative(double s) {
  const double a = -0.5, x = std::abs(s), sign = s < 0 ? -1.0 : 1.0;
  if (x <= 1) return sign * (3 * (a + 2) * x - 2 * (a + 3)) * x;
  if (x < 2) return sign * ((3 * a * x - 10 * a) * x + 8 * a);
  return 0.0;
}

// Value alone from kTaps x kTaps coefficients starting at (ix0, iy0).
template <int kTaps>
double EvaluateValue(const std::vector<double>& coef, int width, int height, int ix0, int iy0, const double* wx,
                     const double* wy) {
  double v = 0;
  const bool inside = ix0 >= 0 && iy0 >= 0 && ix0 + kTaps <= width && iy0 + kTaps <= height;
  for (int j = 0; j < kTaps; ++j) {
    double row = 0;
    if (inside) {
      const double* c = coef.data() + static_cast<std::size_t>(iy0 + j) * width + ix0;
      for (int i = 0; i < kTaps; ++i) row += wx[i] * c[i];
    } else {
      const std::size_t r = static_cast<std::size_t>(Mirror(iy0 + j, height)) * width;
      for (int i = 0; i < kTaps; ++i) row += wx[i] * coef[r + static_cast<std::size_t>(Mirror(ix0 + i, width))];
    }
    v += wy[j] * row;
  }
  return v;
}

}  // namespace

BSpline3::BSpline3(const Image& image)
    : Interpolator(image.width, image.height, Coefficients(image, {kPole})) {}

double BSpline3::Value(double x, double y) const {
  const double fx = std::floor(x), fy = std::floor(y);
  double wx[4], wy[4];
  WeightsValue(x - fx, wx);
  WeightsValue(y - fy, wy);
  return EvaluateValue<4>(coef_, width_, height_, static_cast<int>(fx) - 1, static_cast<int>(fy) - 1, wx, wy);
}

double BSpline3::ValueGradient(double x, double y, double& gx, double& gy) const {
  const double fx = std::floor(x), fy = std::floor(y);
  double wx[4], dx[4], wy[4], dy[4];
  Weights(x - fx, wx, dx);
  Weights(y - fy, wy, dy);
  return Evaluate<4>(coef_, width_, height_, static_cast<int>(fx) - 1, static_cast<int>(fy) - 1, wx, dx, wy, dy, gx, gy);
}

BSpline5::BSpline5(const Image& image)
    : Interpolator(image.width, image.height, Coefficients(image, {kPole5a, kPole5b})) {}

double BSpline5::Value(double x, double y) const {
  const double fx = std::floor(x), fy = std::floor(y);
  double wx[6], wy[6];
  Weights5Value(x - fx, wx);
  Weights5Value(y - fy, wy);
  return EvaluateValue<6>(coef_, width_, height_, static_cast<int>(fx) - 2, static_cast<int>(fy) - 2, wx, wy);
}

double BSpline5::ValueGradient(double x, double y, double& gx, double& gy) const {
  const double fx = std::floor(x), fy = std::floor(y);
  double wx[6], dx[6], wy[6], dy[6];
  Weights5(x - fx, wx, dx);
  Weights5(y - fy, wy, dy);
  return Evaluate<6>(coef_, width_, height_, static_cast<int>(fx) - 2, static_cast<int>(fy) - 2, wx, dx, wy, dy, gx, gy);
}

Bicubic::Bicubic(const Image& image)
    : Interpolator(image.width, image.height, {image.pixels.begin(), image.pixels.end()}) {}

double Bicubic::Value(double x, double y) const {
  const double fx = std::floor(x), fy = std::floor(y);
  double wx[4], wy[4];
  for (int i = 0; i < 4; ++i) {
    wx[i] = Keys(x - fx - (i - 1));
    wy[i] = Keys(y - fy - (i - 1));
  }
  return EvaluateValue<4>(coef_, width_, height_, static_cast<int>(fx) - 1, static_cast<int>(fy) - 1, wx, wy);
}

double Bicubic::ValueGradient(double x, double y, double& gx, double& gy) const {
  const double fx = std::floor(x), fy = std::floor(y);
  double wx[4], dx[4], wy[4], dy[4];
  for (int i = 0; i < 4; ++i) {
    wx[i] = Keys(x - fx - (i - 1));
    dx[i] = KeysDerivative(x - fx - (i - 1));
    wy[i] = Keys(y - fy - (i - 1));
    dy[i] = KeysDerivative(y - fy - (i - 1));
  }
  return Evaluate<4>(coef_, width_, height_, static_cast<int>(fx) - 1, static_cast<int>(fy) - 1, wx, dx, wy, dy, gx, gy);
}

Bilinear::Bilinear(const Image& image)
    : Interpolator(image.width, image.height, {image.pixels.begin(), image.pixels.end()}) {}

double Bilinear::Value(double x, double y) const {
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  const double wx[2] = {1 - tx, tx}, wy[2] = {1 - ty, ty};
  return EvaluateValue<2>(coef_, width_, height_, static_cast<int>(fx), static_cast<int>(fy), wx, wy);
}

double Bilinear::ValueGradient(double x, double y, double& gx, double& gy) const {
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  const double wx[2] = {1 - tx, tx}, wy[2] = {1 - ty, ty}, d[2] = {-1.0, 1.0};
  return Evaluate<2>(coef_, width_, height_, static_cast<int>(fx), static_cast<int>(fy), wx, d, wy, d, gx, gy);
}

}  // namespace rocklab::dic
