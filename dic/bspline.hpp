// Cubic B-spline interpolation of an image (Unser, "Splines: a perfect fit for signal and image
// processing", IEEE Signal Processing Magazine 1999).
//
// The coefficients are computed once per frame by the separable recursive prefilter (pole
// z = sqrt(3) - 2, mirror boundaries), so the spline passes through every pixel; a value and
// its gradient at any sub-pixel position then cost 16 coefficient reads. A cubic spline
// reproduces polynomials up to degree 3 exactly, which keeps the interpolation bias of DIC
// small at every sub-pixel shift.
#pragma once

#include <vector>

#include "dic/image.hpp"

namespace rocklab::dic {

class BSpline3 {
 public:
  explicit BSpline3(const Image& image);
  int width() const { return width_; }
  int height() const { return height_; }
  // Value at (x, y) in pixel coordinates (pixel centres at integers); positions outside the
  // image mirror back in.
  double Value(double x, double y) const;
  // Value and gradient (d/dx, d/dy).
  double ValueGradient(double x, double y, double& gx, double& gy) const;

 private:
  double Coef(int x, int y) const;
  int width_;
  int height_;
  std::vector<double> coef_;
};

}  // namespace rocklab::dic
