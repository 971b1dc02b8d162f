// Image interpolation for DIC: cubic and quintic B-splines (Unser, "Splines: a perfect fit for
// signal and image processing", IEEE Signal Processing Magazine 1999), Keys' cubic convolution
// and bilinear.
//
// The B-spline coefficients are computed once per frame by the separable recursive prefilter
// (mirror boundaries), so the spline passes through every pixel; a value then costs (n+1)^2
// coefficient reads for degree n. A spline of degree n reproduces polynomials up to degree n
// exactly, which keeps the interpolation bias of DIC small at every sub-pixel shift.
//
// The coefficients are stored with a mirrored margin of kPad pixels, so every position inside
// the image (and up to a pixel or two beyond it) is read without index checks; the kernels are
// inline here so the IC-GN loop, which calls them through the concrete (final) class, compiles
// to straight-line code.
#pragma once

#include <cstddef>
#include <vector>

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#define ROCKLAB_DIC_AVX2 1
#endif

#include "dic/image.hpp"

namespace rocklab::dic {

// Interpolation the IC-GN matches through; one dispatch per subset, not per pixel.
class Interpolator {
 public:
  virtual ~Interpolator() = default;
  int width() const { return width_; }
  int height() const { return height_; }
  // Value at (x, y) in pixel coordinates (pixel centres at integers); positions outside the
  // image mirror back in.
  virtual double Value(double x, double y) const = 0;
  // Value and gradient (d/dx, d/dy).
  virtual double ValueGradient(double x, double y, double& gx, double& gy) const = 0;
  // Recomputes the coefficients for another frame, reusing the buffer (no allocation when the
  // size is unchanged).
  void Assign(const Image& image);
  // Each final class also has an inline ValueIn(x, y): the value for 0 <= x <= width - 1 and
  // 0 <= y <= height - 1 only, with no check and no branch (the IC-GN's vectorised inner loop).

 protected:
  static constexpr int kPad = 4;
  // The coefficients of `image`: the pixels prefiltered by the B-spline poles (none: the
  // pixels themselves, for the interpolating kernels).
  Interpolator(const Image& image, std::vector<double> poles);
  // floor(x) without a libm call.
  static int Floor(double x) {
    const int i = static_cast<int>(x);
    return i - (x < i);
  }
  // w[i] = sum_d c[d][i] t^d for every tap i, by Horner's rule across the taps at once (one
  // vector FMA per degree).
  template <int kTaps, int kDegree>
  static void Polynomial(const double (&c)[kDegree + 1][kTaps], double t, double* w) {
#ifdef ROCKLAB_DIC_AVX2
    if constexpr (kTaps == 4) {
      const __m256d tv = _mm256_set1_pd(t);
      __m256d v = _mm256_loadu_pd(c[kDegree]);
      for (int d = kDegree - 1; d >= 0; --d) v = _mm256_fmadd_pd(v, tv, _mm256_loadu_pd(c[d]));
      _mm256_storeu_pd(w, v);
      return;
    }
    if constexpr (kTaps == 6) {
      const __m256d tv = _mm256_set1_pd(t);
      const __m128d th = _mm_set1_pd(t);
      __m256d v = _mm256_loadu_pd(c[kDegree]);
      __m128d h = _mm_loadu_pd(c[kDegree] + 4);
      for (int d = kDegree - 1; d >= 0; --d) {
        v = _mm256_fmadd_pd(v, tv, _mm256_loadu_pd(c[d]));
        h = _mm_fmadd_pd(h, th, _mm_loadu_pd(c[d] + 4));
      }
      _mm256_storeu_pd(w, v);
      _mm_storeu_pd(w + 4, h);
      return;
    }
#endif
    for (int i = 0; i < kTaps; ++i) w[i] = c[kDegree][i];
    for (int d = kDegree - 1; d >= 0; --d) {
      for (int i = 0; i < kTaps; ++i) w[i] = w[i] * t + c[d][i];
    }
  }
  // sum_j wy[j] sum_i wx[i] c(ix0 + i, iy0 + j).
  template <int kTaps>
  double Sum(int ix0, int iy0, const double* wx, const double* wy) const {
    if (!Padded(ix0, iy0, kTaps)) return SumMirrored(kTaps, ix0, iy0, wx, wy);
    return SumPadded<kTaps>(ix0, iy0, wx, wy);
  }
  // The same sum for taps inside the padded coefficients.
  template <int kTaps>
  double SumPadded(int ix0, int iy0, const double* wx, const double* wy) const {
    const double* c = Row(iy0) + ix0;
#ifdef ROCKLAB_DIC_AVX2
    if constexpr (kTaps == 4 || kTaps == 6) {
      // The rows weighted by wy (four taps per vector, the quintic's last two in a half
      // vector), then the dot product with wx.
      __m256d acc = _mm256_mul_pd(_mm256_broadcast_sd(wy), _mm256_loadu_pd(c));
      __m128d acc2 = _mm_setzero_pd();
      if constexpr (kTaps == 6) acc2 = _mm_mul_pd(_mm_set1_pd(wy[0]), _mm_loadu_pd(c + 4));
      for (int j = 1; j < kTaps; ++j) {
        const double* cj = c + static_cast<std::ptrdiff_t>(j) * stride_;
        acc = _mm256_fmadd_pd(_mm256_broadcast_sd(wy + j), _mm256_loadu_pd(cj), acc);
        if constexpr (kTaps == 6)
          acc2 = _mm_fmadd_pd(_mm_set1_pd(wy[j]), _mm_loadu_pd(cj + 4), acc2);
      }
      const __m256d prod = _mm256_mul_pd(acc, _mm256_loadu_pd(wx));
      __m128d s = _mm_add_pd(_mm256_castpd256_pd128(prod), _mm256_extractf128_pd(prod, 1));
      if constexpr (kTaps == 6) s = _mm_fmadd_pd(acc2, _mm_loadu_pd(wx + 4), s);
      return _mm_cvtsd_f64(_mm_add_sd(s, _mm_unpackhi_pd(s, s)));
    }
#endif
    // The rows weighted by wy first (whole rows of kTaps coefficients), then wx.
    double acc[kTaps] = {};
    for (int j = 0; j < kTaps; ++j, c += stride_) {
      for (int i = 0; i < kTaps; ++i) acc[i] += wy[j] * c[i];
    }
    double v = 0;
    for (int i = 0; i < kTaps; ++i) v += wx[i] * acc[i];
    return v;
  }
  // The same sum and its x and y derivatives with derivative weights dx, dy.
  template <int kTaps>
  double SumGradient(int ix0, int iy0, const double* wx, const double* dx, const double* wy,
                     const double* dy, double& gx, double& gy) const {
    gx = Sum<kTaps>(ix0, iy0, dx, wy);
    gy = Sum<kTaps>(ix0, iy0, wx, dy);
    return Sum<kTaps>(ix0, iy0, wx, wy);
  }

 private:
  bool Padded(int ix0, int iy0, int taps) const {
    return ix0 >= -kPad && iy0 >= -kPad && ix0 + taps <= width_ + kPad &&
           iy0 + taps <= height_ + kPad;
  }
  const double* Row(int iy) const {
    return coef_.data() + static_cast<std::ptrdiff_t>(iy + kPad) * stride_ + kPad;
  }
  double SumMirrored(int taps, int ix0, int iy0, const double* wx, const double* wy) const;
  std::vector<double> poles_;
  int width_ = 0;
  int height_ = 0;
  int stride_ = 0;
  std::vector<double> coef_;  // (width + 2 kPad) x (height + 2 kPad), mirrored margin
};

class BSpline3 final : public Interpolator {
 public:
  explicit BSpline3(const Image& image);
  double Value(double x, double y) const override {
    const int ix = Floor(x), iy = Floor(y);
    double wx[4], wy[4];
    Weights(x - ix, wx);
    Weights(y - iy, wy);
    return Sum<4>(ix - 1, iy - 1, wx, wy);
  }
  double ValueIn(double x, double y) const {
    const int ix = static_cast<int>(x), iy = static_cast<int>(y);
    double wx[4], wy[4];
    Weights(x - ix, wx);
    Weights(y - iy, wy);
    return SumPadded<4>(ix - 1, iy - 1, wx, wy);
  }
  double ValueGradient(double x, double y, double& gx, double& gy) const override;
  // Cubic B-spline weights for fractional offset t in [0, 1) at taps -1, 0, 1, 2:
  // (1 - t)^3 / 6, 2/3 - t^2 + t^3 / 2, (1 + 3 t + 3 t^2 - 3 t^3) / 6, t^3 / 6.
  static void Weights(double t, double w[4]) {
    static constexpr double kC[4][4] = {{1.0 / 6, 2.0 / 3, 1.0 / 6, 0.0},
                                        {-0.5, 0.0, 0.5, 0.0},
                                        {0.5, -1.0, 0.5, 0.0},
                                        {-1.0 / 6, 0.5, -0.5, 1.0 / 6}};
    Polynomial<4, 3>(kC, t, w);
  }
};

// Quintic B-spline (poles -0.4305753, -0.0430963): 36 coefficients per value, reproduces
// polynomials up to degree 5 and has a far smaller interpolation bias than the cubic.
class BSpline5 final : public Interpolator {
 public:
  explicit BSpline5(const Image& image);
  double Value(double x, double y) const override {
    const int ix = Floor(x), iy = Floor(y);
    double wx[6], wy[6];
    Weights(x - ix, wx);
    Weights(y - iy, wy);
    return Sum<6>(ix - 2, iy - 2, wx, wy);
  }
  double ValueIn(double x, double y) const {
    const int ix = static_cast<int>(x), iy = static_cast<int>(y);
    double wx[6], wy[6];
    Weights(x - ix, wx);
    Weights(y - iy, wy);
    return SumPadded<6>(ix - 2, iy - 2, wx, wy);
  }
  double ValueGradient(double x, double y, double& gx, double& gy) const override;
  // Quintic weights for taps floor(x) - 2 .. floor(x) + 3: beta5(t + 2 - i) expanded in powers
  // of t (times 120: (1 - t)^5; 26 - 50 t + 20 t^2 + 20 t^3 - 20 t^4 + 5 t^5; 66 - 60 t^2 +
  // 30 t^4 - 10 t^5; and mirrored).
  static void Weights(double t, double w[6]) {
    static constexpr double k = 1.0 / 120;
    static constexpr double kC[6][6] = {{1 * k, 26 * k, 66 * k, 26 * k, 1 * k, 0},
                                        {-5 * k, -50 * k, 0, 50 * k, 5 * k, 0},
                                        {10 * k, 20 * k, -60 * k, 20 * k, 10 * k, 0},
                                        {-10 * k, 20 * k, 0, -20 * k, 10 * k, 0},
                                        {5 * k, -20 * k, 30 * k, -20 * k, 5 * k, 0},
                                        {-1 * k, 5 * k, -10 * k, 10 * k, -5 * k, 1 * k}};
    Polynomial<6, 5>(kC, t, w);
  }
};

// Keys cubic convolution (a = -0.5) on the raw pixels: no prefilter, reproduces quadratics;
// cheaper than the B-splines and with a larger interpolation bias.
class Bicubic final : public Interpolator {
 public:
  explicit Bicubic(const Image& image);
  double Value(double x, double y) const override {
    const int ix = Floor(x), iy = Floor(y);
    double wx[4], wy[4];
    Weights(x - ix, wx);
    Weights(y - iy, wy);
    return Sum<4>(ix - 1, iy - 1, wx, wy);
  }
  double ValueIn(double x, double y) const {
    const int ix = static_cast<int>(x), iy = static_cast<int>(y);
    double wx[4], wy[4];
    Weights(x - ix, wx);
    Weights(y - iy, wy);
    return SumPadded<4>(ix - 1, iy - 1, wx, wy);
  }
  double ValueGradient(double x, double y, double& gx, double& gy) const override;
  // Keys' kernel at the taps -1, 0, 1, 2 for fractional offset t in [0, 1):
  // -t^3/2 + t^2 - t/2, 3t^3/2 - 5t^2/2 + 1, -3t^3/2 + 2t^2 + t/2, t^3/2 - t^2/2.
  static void Weights(double t, double w[4]) {
    static constexpr double kC[4][4] = {{0.0, 1.0, 0.0, 0.0},
                                        {-0.5, 0.0, 0.5, 0.0},
                                        {1.0, -2.5, 2.0, -0.5},
                                        {-0.5, 1.5, -1.5, 0.5}};
    Polynomial<4, 3>(kC, t, w);
  }
};

// Bilinear interpolation: reproduces linear functions only; its gradient jumps at pixel edges.
class Bilinear final : public Interpolator {
 public:
  explicit Bilinear(const Image& image);
  double Value(double x, double y) const override {
    const int ix = Floor(x), iy = Floor(y);
    const double tx = x - ix, ty = y - iy;
    const double wx[2] = {1 - tx, tx}, wy[2] = {1 - ty, ty};
    return Sum<2>(ix, iy, wx, wy);
  }
  double ValueIn(double x, double y) const {
    const int ix = static_cast<int>(x), iy = static_cast<int>(y);
    const double tx = x - ix, ty = y - iy;
    const double wx[2] = {1 - tx, tx}, wy[2] = {1 - ty, ty};
    return SumPadded<2>(ix, iy, wx, wy);
  }
  double ValueGradient(double x, double y, double& gx, double& gy) const override;
};

}  // namespace rocklab::dic
