#include "dic/bspline.hpp"

#include <cmath>

namespace rocklab::dic {

namespace {

constexpr double kPole = -0.26794919243112270;  // sqrt(3) - 2

// In-place cubic B-spline prefilter of one line with mirror (whole-sample symmetric) boundaries.
void Prefilter(double* c, int n, int stride) {
  if (n == 1) return;
  const double z = kPole;
  const double lambda = (1 - z) * (1 - 1 / z);
  for (int i = 0; i < n; ++i) c[i * stride] *= lambda;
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

int Mirror(int i, int n) {
  if (n == 1) return 0;
  const int period = 2 * n - 2;
  i = std::abs(i) % period;
  return i < n ? i : period - i;
}

// Cubic B-spline weights for fractional offset t in [0, 1) at taps -1, 0, 1, 2, and their
// derivatives.
void Weights(double t, double w[4], double d[4]) {
  const double t2 = t * t, t3 = t2 * t;
  const double s = 1 - t;
  w[0] = s * s * s / 6;
  w[1] = (4 - 6 * t2 + 3 * t3) / 6;
  w[2] = (1 + 3 * t + 3 * t2 - 3 * t3) / 6;
  w[3] = t3 / 6;
  d[0] = -s * s / 2;
  d[1] = (-4 * t + 3 * t2) / 2;
  d[2] = (1 + 2 * t - 3 * t2) / 2;
  d[3] = t2 / 2;
}

}  // namespace

BSpline3::BSpline3(const Image& image) : width_(image.width), height_(image.height) {
  coef_.assign(image.pixels.begin(), image.pixels.end());
  for (int y = 0; y < height_; ++y) Prefilter(coef_.data() + static_cast<std::size_t>(y) * width_, width_, 1);
  for (int x = 0; x < width_; ++x) Prefilter(coef_.data() + x, height_, width_);
}

double BSpline3::Coef(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) {
    x = Mirror(x, width_);
    y = Mirror(y, height_);
  }
  return coef_[static_cast<std::size_t>(y) * width_ + x];
}

double BSpline3::Value(double x, double y) const {
  double gx = 0, gy = 0;
  return ValueGradient(x, y, gx, gy);
}

double BSpline3::ValueGradient(double x, double y, double& gx, double& gy) const {
  const double fx = std::floor(x), fy = std::floor(y);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  double wx[4], dx[4], wy[4], dy[4];
  Weights(x - fx, wx, dx);
  Weights(y - fy, wy, dy);
  double v = 0;
  gx = 0;
  gy = 0;
  const bool inside = ix >= 1 && iy >= 1 && ix + 2 < width_ && iy + 2 < height_;
  for (int j = 0; j < 4; ++j) {
    double row_v = 0, row_d = 0;
    if (inside) {
      const double* c = coef_.data() + static_cast<std::size_t>(iy - 1 + j) * width_ + (ix - 1);
      for (int i = 0; i < 4; ++i) {
        row_v += wx[i] * c[i];
        row_d += dx[i] * c[i];
      }
    } else {
      for (int i = 0; i < 4; ++i) {
        const double c = Coef(ix - 1 + i, iy - 1 + j);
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

}  // namespace rocklab::dic
