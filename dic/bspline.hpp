// Cubic B-spline interpolation of an image (Unser, "Splines: a perfect fit for signal and image
// processing", IEEE Signal Processing Magazine 1999).
//
// The coefficients are computed once per frame by the separable recursive prefilter (pole
// z = sqrt(3) - 2, mirror boundaries), so the spline passes through every pixel; a value and
// its gradient at any sub-pixel position then cost 16 coefficient reads. A cubic spline
// reproduces polynomials up to degree 3 exactly, which keeps the interpolation bias of DIC
// small at every sub-pixel shift.
#pragma once

#include <utility>
#include <vector>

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

 protected:
  // `coef` holds width * height interpolation coefficients (the pixels themselves for the
  // interpolating kernels, the prefiltered spline coefficients for the B-splines).
  Interpolator(int width, int height, std::vector<double> coef)
      : width_(width), height_(height), coef_(std::move(coef)) {}
  int width_;
  int height_;
  std::vector<double> coef_;
};

class BSpline3 final : public Interpolator {
 public:
  explicit BSpline3(const Image& image);
  double Value(double x, double y) const override;
  double ValueGradient(double x, double y, double& gx, double& gy) const override;
};

// Quintic B-spline (poles -0.4305753, -0.0430963): 36 coefficients per value, reproduces
// polynomials up to degree 5 and has a far smaller interpolation bias than the cubic.
class BSpline5 final : public Interpolator {
 public:
  explicit BSpline5(const Image& image);
  double Value(double x, double y) const override;
  double ValueGradient(double x, double y, double& gx, double& gy) const override;
};

// Keys cubic convolution (a = -0.5) on the raw pixels: no prefilter, reproduces quadratics;
// cheaper than the B-splines and with a larger interpolation bias.
class Bicubic final : public Interpolator {
 public:
  explicit Bicubic(const Image& image);
  double Value(double x, double y) const override;
  double ValueGradient(double x, double y, double& gx, double& gy) const override;
};

// Bilinear interpolation: reproduces linear functions only; its gradient jumps at pixel edges.
class Bilinear final : public Interpolator {
 public:
  explicit Bilinear(const Image& image);
  double Value(double x, double y) const override;
  double ValueGradient(double x, double y, double& gx, double& gy) const override;
};

}  // namespace rocklab::dic
