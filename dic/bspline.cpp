#include "dic/bspline.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace rocklab::dic {

namespace {

constexpr double kPole = -0.26794919243112270;  // sqrt(3) - 2
constexpr double kPole5a = -0.43057534709997379;
constexpr double kPole5b = -0.043096288203264652;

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

// The same pole pass on the columns x0 .. x0 + count - 1 of n rows `width` apart at once, as sweeps
// along the rows (contiguous in memory, vectorised across the columns).
void PrefilterPoleColumns(double* c, int width, int n, double z, int x0, int count) {
  const std::size_t w = static_cast<std::size_t>(count);
  const auto row = [c, width, x0](int i) { return c + static_cast<std::size_t>(i) * width + x0; };
  std::vector<double> sum(row(0), row(0) + w);
  const double z2n = std::pow(z, 2 * n - 2), zn = std::pow(z, n - 1);
  for (std::size_t x = 0; x < w; ++x) sum[x] += zn * row(n - 1)[x];
  double zk = z, zr = z2n / z;
  for (int k = 1; k <= n - 2; ++k) {
    const double f = zk + zr;
    const double* r = row(k);
    for (std::size_t x = 0; x < w; ++x) sum[x] += f * r[x];
    zk *= z;
    zr /= z;
  }
  for (std::size_t x = 0; x < w; ++x) row(0)[x] = sum[x] / (1 - z2n);
  for (int i = 1; i < n; ++i) {
    double* r = row(i);
    const double* p = row(i - 1);
    for (std::size_t x = 0; x < w; ++x) r[x] += z * p[x];
  }
  const double g = z / (z * z - 1);
  for (std::size_t x = 0; x < w; ++x) row(n - 1)[x] = g * (row(n - 1)[x] + z * row(n - 2)[x]);
  for (int i = n - 2; i >= 0; --i) {
    double* r = row(i);
    const double* q = row(i + 1);
    for (std::size_t x = 0; x < w; ++x) r[x] = z * (q[x] - r[x]);
  }
}

int Mirror(int i, int n) {
  if (n == 1) return 0;
  const int period = 2 * n - 2;
  i = std::abs(i) % period;
  return i < n ? i : period - i;
}

// Centred quartic B-spline, piecewise (no powers).
double Beta4(double s) {
  s = std::abs(s);
  const double s2 = s * s;
  if (s < 0.5) return 115.0 / 192.0 - 0.625 * s2 + 0.25 * s2 * s2;
  if (s < 1.5)
    return 55.0 / 96.0 + (5.0 / 24.0) * s - 1.25 * s2 + (5.0 / 6.0) * s2 * s - s2 * s2 / 6.0;
  if (s < 2.5) {
    const double t = 2.5 - s;
    const double t2 = t * t;
    return t2 * t2 / 24.0;
  }
  return 0.0;
}

}  // namespace

Interpolator::Interpolator(const Image& image, std::vector<double> poles)
    : poles_(std::move(poles)) {
  Assign(image);
}

void Interpolator::Assign(const Image& image) {
  width_ = image.width;
  height_ = image.height;
  stride_ = width_ + 2 * kPad;
  coef_.resize(static_cast<std::size_t>(stride_) * (height_ + 2 * kPad));  // reuses the buffer
  double* interior = coef_.data() + static_cast<std::size_t>(kPad) * stride_ + kPad;
  const auto row = [&](int y) { return interior + static_cast<std::ptrdiff_t>(y) * stride_; };
  // The prefilter gain prod (1 - z)(1 - 1/z), once for the rows and once for the columns.
  double lambda = 1.0;
  for (double z : poles_) lambda *= (1 - z) * (1 - 1 / z);
  const double gain = (width_ > 1 ? lambda : 1.0) * (height_ > 1 ? lambda : 1.0);
  // The pixels times the gain, then every row and every column prefiltered in place.
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (int y = 0; y < height_; ++y) {
      double* r = row(y);
      const float* src = image.pixels.data() + static_cast<std::size_t>(y) * width_;
      for (int x = 0; x < width_; ++x) r[x] = gain * src[x];
      if (width_ > 1) {
        for (double z : poles_) PrefilterPole(r, width_, 1, z);
      }
    }
    constexpr int kBlock = 64;  // columns per task: 512 bytes of each row
    const int blocks = (width_ + kBlock - 1) / kBlock;
    if (height_ > 1 && !poles_.empty()) {
#pragma omp for schedule(static)
      for (int b = 0; b < blocks; ++b) {
        const int x0 = b * kBlock, count = std::min(kBlock, width_ - x0);
        for (double z : poles_) PrefilterPoleColumns(interior, stride_, height_, z, x0, count);
      }
    }
    // The mirrored margin: left and right of every row, then whole rows above and below.
#pragma omp for schedule(static)
    for (int y = 0; y < height_; ++y) {
      double* r = row(y);
      for (int x = -kPad; x < 0; ++x) r[x] = r[Mirror(x, width_)];
      for (int x = width_; x < width_ + kPad; ++x) r[x] = r[Mirror(x, width_)];
    }
  }
  for (int y = -kPad; y < 0; ++y)
    std::copy(row(Mirror(y, height_)) - kPad, row(Mirror(y, height_)) + width_ + kPad,
              row(y) - kPad);
  for (int y = height_; y < height_ + kPad; ++y) {
    std::copy(row(Mirror(y, height_)) - kPad, row(Mirror(y, height_)) + width_ + kPad,
              row(y) - kPad);
  }
}

double Interpolator::SumMirrored(int taps, int ix0, int iy0, const double* wx,
                                 const double* wy) const {
  double v = 0;
  for (int j = 0; j < taps; ++j) {
    const double* row = Row(Mirror(iy0 + j, height_));
    double s = 0;
    for (int i = 0; i < taps; ++i) s += wx[i] * row[Mirror(ix0 + i, width_)];
    v += wy[j] * s;
  }
  return v;
}

BSpline3::BSpline3(const Image& image) : Interpolator(image, {kPole}) {}

double BSpline3::ValueGradient(double x, double y, double& gx, double& gy) const {
  const int ix = Floor(x), iy = Floor(y);
  double wx[4], wy[4];
  const double tx = x - ix, ty = y - iy;
  Weights(tx, wx);
  Weights(ty, wy);
  // Derivative weights: the quadratic B-spline differences.
  const double dx[4] = {-0.5 * (1 - tx) * (1 - tx), (-4 * tx + 3 * tx * tx) / 2,
                        (1 + 2 * tx - 3 * tx * tx) / 2, tx * tx / 2};
  const double dy[4] = {-0.5 * (1 - ty) * (1 - ty), (-4 * ty + 3 * ty * ty) / 2,
                        (1 + 2 * ty - 3 * ty * ty) / 2, ty * ty / 2};
  return SumGradient<4>(ix - 1, iy - 1, wx, dx, wy, dy, gx, gy);
}

BSpline5::BSpline5(const Image& image) : Interpolator(image, {kPole5a, kPole5b}) {}

double BSpline5::ValueGradient(double x, double y, double& gx, double& gy) const {
  const int ix = Floor(x), iy = Floor(y);
  const double tx = x - ix, ty = y - iy;
  double wx[6], wy[6], dx[6], dy[6];
  Weights(tx, wx);
  Weights(ty, wy);
  // Derivative weights beta4(s + 1/2) - beta4(s - 1/2) at s = x - tap.
  for (int i = 0; i < 6; ++i) {
    dx[i] = Beta4(tx + 2.5 - i) - Beta4(tx + 1.5 - i);
    dy[i] = Beta4(ty + 2.5 - i) - Beta4(ty + 1.5 - i);
  }
  return SumGradient<6>(ix - 2, iy - 2, wx, dx, wy, dy, gx, gy);
}

Bicubic::Bicubic(const Image& image) : Interpolator(image, {}) {}

double Bicubic::ValueGradient(double x, double y, double& gx, double& gy) const {
  const int ix = Floor(x), iy = Floor(y);
  const double tx = x - ix, ty = y - iy;
  double wx[4], wy[4];
  Weights(tx, wx);
  Weights(ty, wy);
  // d/dt of the weights.
  const auto derivative = [](double t, double d[4]) {
    const double t2 = t * t;
    d[0] = -1.5 * t2 + 2 * t - 0.5;
    d[1] = 4.5 * t2 - 5 * t;
    d[2] = -4.5 * t2 + 4 * t + 0.5;
    d[3] = 1.5 * t2 - t;
  };
  double dx[4], dy[4];
  derivative(tx, dx);
  derivative(ty, dy);
  return SumGradient<4>(ix - 1, iy - 1, wx, dx, wy, dy, gx, gy);
}

Bilinear::Bilinear(const Image& image) : Interpolator(image, {}) {}

double Bilinear::ValueGradient(double x, double y, double& gx, double& gy) const {
  const int ix = Floor(x), iy = Floor(y);
  const double tx = x - ix, ty = y - iy;
  const double wx[2] = {1 - tx, tx}, wy[2] = {1 - ty, ty}, d[2] = {-1.0, 1.0};
  return SumGradient<2>(ix, iy, wx, d, wy, d, gx, gy);
}

}  // namespace rocklab::dic
