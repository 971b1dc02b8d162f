// Sub-pixel subset matching by the inverse-compositional Gauss-Newton algorithm (IC-GN) with
// the zero-mean normalised sum of squared differences (ZNSSD), first-order (affine) shape
// function. Pan, Li & Tong, "Fast, robust and accurate digital image correlation calculation
// without redundant computations", Experimental Mechanics 53 (2013) 1277-1289.
//
// For a subset of (2r+1)^2 reference pixels f around (x0, y0) the reference gradients, the
// steepest-descent images J = grad f . dW/dp and the Hessian H = sum J J^T are computed once;
// each iteration interpolates the target g at the warped points, solves
//   dp = -H^-1 sum J [ (f - f_m) - (df/dg) (g - g_m) ]
// and composes W(p) <- W(p) o W(dp)^-1. ZNCC = 1 - ZNSSD / 2. A point whose subset has no
// texture, leaves the image, or does not converge gets that status, never a made-up value.
#pragma once

#include <array>
#include <vector>

#include "dic/bspline.hpp"
#include "dic/image.hpp"

namespace rocklab::dic {

enum class PointStatus { kOk, kUntextured, kOutsideImage, kNotConverged, kLowCorrelation, kNotReached };

const char* ToString(PointStatus status);

// First-order shape function: u(xi) = u + ux xi_x + uy xi_y, likewise v.
struct Warp {
  double u = 0, ux = 0, uy = 0, v = 0, vx = 0, vy = 0;
};

struct IcgnOptions {
  int subset_radius = 10;       // px, subsets of (2 r + 1)^2 pixels
  int max_iterations = 40;
  double tolerance = 1e-5;      // px, |dp| with gradient terms scaled by r
  double min_zncc = 0.8;        // below: kLowCorrelation
};

struct IcgnResult {
  Warp warp;
  double zncc = 0.0;
  int iterations = 0;
  PointStatus status = PointStatus::kNotReached;
};

// One reference subset, prepared once, matched against any number of targets. Holds its own
// buffers: Match allocates nothing.
class ReferenceSubset {
 public:
  ReferenceSubset(const Image& reference, const Interpolator& reference_spline, int x0, int y0,
                  const IcgnOptions& options);
  // Re-prepares the same buffers for another centre (no allocation).
  void Reset(int x0, int y0);
  PointStatus status() const { return status_; }
  IcgnResult Match(const Interpolator& target, const Warp& initial);

 private:
  const Image& reference_;
  const Interpolator& spline_;
  template <class Spline>
  IcgnResult MatchWith(const Spline& target, const Warp& initial);

  IcgnOptions o_;
  int x0_, y0_;
  std::vector<std::array<double, 2>> grad_;  // scratch: reference gradients
  PointStatus status_ = PointStatus::kOk;
  std::vector<double> f_;                    // f - f_m
  std::vector<std::array<double, 6>> j_;     // steepest-descent images
  std::array<double, 36> h_inv_{};           // H^-1, row-major
  double df_ = 0.0;                          // sqrt(sum (f - f_m)^2)
  std::vector<double> g_;                    // scratch: target values
};

}  // namespace rocklab::dic
