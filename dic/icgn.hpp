// Sub-pixel subset matching by the inverse-compositional Gauss-Newton algorithm (IC-GN) with
// the zero-mean normalised sum of squared differences (ZNSSD). Pan, Li & Tong, "Fast, robust and
// accurate digital image correlation calculation without redundant computations", Experimental
// Mechanics 53 (2013) 1277-1289; second-order shape function as Gao, Cheng, Su & Qian, "High-
// efficiency and high-accuracy digital image correlation for three-dimensional measurement",
// Optics and Lasers in Engineering 65 (2015) 73-80.
//
// For a subset of (2r+1)^2 reference pixels f around (x0, y0) the steepest-descent images
// J = grad f . dW/dp and the Hessian H = sum J J^T are computed once (the reference gradients
// once per reference frame, in ReferenceFrame); each iteration interpolates the target g at the
// warped points, solves
//   dp = -H^-1 sum J [ (f - f_m) - (df/dg) (g - g_m) ]
// and composes W(p) <- W(p) o W(dp)^-1. ZNCC = 1 - ZNSSD / 2. A point whose subset has no
// texture, leaves the image, or does not converge gets that status, never a made-up value.
#pragma once

#include <array>
#include <vector>

#include "dic/bspline.hpp"
#include "dic/image.hpp"

namespace rocklab::dic {

enum class PointStatus {
  kOk,
  kUntextured,
  kOutsideImage,
  kNotConverged,
  kLowCorrelation,
  kNotReached,    // not reached by propagation, or outside the ROI
  kLost,          // not matched in the frame the reference moved to, so no longer followed
  kInconsistent,  // converged, but off its neighbours' field or far below the frame's correlation,
                  // even when re-guessed
};

const char* ToString(PointStatus status);

// Shape function about the subset centre, in offsets (xi, eta) from it:
//   u(xi, eta) = u + ux xi + uy eta + uxx xi^2 / 2 + uxy xi eta + uyy eta^2 / 2, likewise v.
// First order (affine) leaves the second derivatives at zero.
struct Warp {
  double u = 0, ux = 0, uy = 0, v = 0, vx = 0, vy = 0;
  double uxx = 0, uxy = 0, uyy = 0, vxx = 0, vxy = 0, vyy = 0;
};

// The same warp re-expanded about the point (dx, dy) from the centre (exact for the quadratic).
Warp Recentred(const Warp& w, double dx, double dy);

struct IcgnOptions {
  int subset_radius = 10;  // px, subsets of (2 r + 1)^2 pixels
  int shape_order = 1;     // 1: affine, 2: quadratic
  int max_iterations = 40;
  double tolerance = 1e-4;  // px: stop when |dp| (gradient terms scaled by r) is below
  double min_zncc = 0.8;    // below: kLowCorrelation
};

struct IcgnResult {
  Warp warp;
  double zncc = 0.0;
  int iterations = 0;
  PointStatus status = PointStatus::kNotReached;
  // For the uncertainty: the subset's (H^-1)_uu and (H^-1)_vv (px^2 per grey level^2), and its
  // residual grey-level variance at convergence, sum e^2 / (pixels - parameters), with
  // sum e^2 = ZNSSD x sum (f - f_m)^2. Both images' noise sigma^2 in e gives cov(p) = 2 sigma^2
  // H^-1.
  double h_inv_u = 0.0, h_inv_v = 0.0;
  double residual_variance = 0.0;
};

// A reference frame ready for matching: grey levels and their interpolated gradients at every
// pixel, computed once and shared by all subsets and threads.
class ReferenceFrame {
 public:
  ReferenceFrame(const Image& image, const Interpolator& spline);
  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t Index(int x, int y) const { return static_cast<std::size_t>(y) * width_ + x; }
  const std::vector<double>& f() const { return f_; }
  const std::vector<double>& gx() const { return gx_; }
  const std::vector<double>& gy() const { return gy_; }

 private:
  int width_, height_;
  std::vector<double> f_, gx_, gy_;
};

// One reference subset, prepared by Reset, matched against any number of targets. Holds its
// own buffers: Reset and Match allocate nothing.
class ReferenceSubset {
 public:
  ReferenceSubset(const ReferenceFrame& reference, const IcgnOptions& options);
  // Prepares the subset centred at (x0, y0).
  void Reset(int x0, int y0);
  PointStatus status() const { return status_; }
  IcgnResult Match(const Interpolator& target, const Warp& initial);

 private:
  template <int kOrder, class Spline>
  IcgnResult MatchWith(const Spline& target, const Warp& initial);
  template <int kOrder>
  void Prepare();
  // The parts of one IC-GN iteration (dic/icgn.cpp).
  template <int kOrder>
  bool WarpedInside(const Warp& p, double width, double height) const;
  template <int kOrder, class Spline>
  double SampleTarget(const Spline& target, const Warp& p);
  template <int kOrder>
  double Residuals(double mean, double ratio, double* b) const;
  template <int kOrder>
  void Solve(const double* b, double* d) const;

  const ReferenceFrame& ref_;
  IcgnOptions o_;
  int x0_ = 0, y0_ = 0;
  PointStatus status_ = PointStatus::kNotReached;
  std::vector<double> f_;            // f - f_m
  std::vector<double> gx_, gy_;      // reference gradients over the subset
  std::array<double, 144> h_inv_{};  // H^-1, row-major, 6 x 6 or 12 x 12
  double df_ = 0.0;                  // sqrt(sum (f - f_m)^2)
  std::vector<double> g_;            // scratch: target values
};

}  // namespace rocklab::dic
