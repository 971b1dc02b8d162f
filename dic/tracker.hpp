// Tracking a grid of points through a frame sequence.
//
// The points lie on a regular grid of spacing `step` over the ROI's bounding box; those inside
// the ROI are tracked. Frame 1 starts from seeds: the point nearest the ROI centre is found by
// an integer ZNCC search (OpenCV matchTemplate) over +-search_radius px, refined by IC-GN, and
// the match then spreads by reliability-guided propagation (Pan 2009): the best-correlated
// matched point hands its warp, extrapolated by its gradients, to its unmatched neighbours;
// unreached islands get their own seeds. Later frames start every point from its previous
// warp (OpenMP across points), and points that fail are re-started from matched neighbours.
// Strains come from dic/strain.hpp on each frame; gauges read the fields.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/progress.hpp"
#include "dic/bspline.hpp"
#include "dic/config.hpp"
#include "dic/icgn.hpp"
#include "dic/image.hpp"
#include "dic/strain.hpp"

namespace rocklab::dic {

struct TrackResult {
  int cols = 0;
  int rows = 0;
  double step = 0.0;                      // px
  double origin_x = 0.0, origin_y = 0.0;  // px, grid point (0, 0)
  int frames = 0;
  std::vector<double> x, y;          // px, reference positions of the N grid points
  std::vector<std::uint8_t> in_roi;  // N
  // F x N, frame-major; frame 0 is the reference (zero displacement).
  std::vector<double> u, v, zncc;
  // F x N: the standard deviation of u and v from the image noise, sqrt(2 sigma^2 (H^-1)_uu) with
  // sigma the frame's noise (0 where not matched); F: that noise in grey levels, estimated from
  // the matches' residuals (the median of sum e^2 / (pixels - parameters) / 2).
  std::vector<double> sigma_u, sigma_v;
  std::vector<double> noise;
  std::vector<PointStatus> status;
  std::vector<double> exx, eyy, exy, e1, e2;                     // e1 >= e2 principal strains
  StrainMeasure strain_measure = StrainMeasure::kGreenLagrange;  // what exx... hold
  std::vector<std::uint8_t> valid;          // displacement and strain both valid
  std::vector<int> reference_frame;         // F: the frame each frame was matched against
  std::vector<std::vector<double>> gauges;  // per gauge, per frame: strain
  std::size_t points() const { return x.size(); }
};

TrackResult Track(const DicConfig& config, const std::vector<Image>& frames,
                  core::Progress& progress);

// The frame smoothed by a Gaussian of `sigma` px (mirror boundaries); sigma <= 0: unchanged.
Image Prefiltered(const Image& image, double sigma);
// What that smoothing leaves of white noise: the prefiltered noise's standard deviation over
// the frame's (1 for sigma <= 0).
double PrefilterNoiseGain(double sigma);
// The interpolator of `kind` over `image`.
std::unique_ptr<Interpolator> MakeInterpolator(const Image& image, Interpolation kind);

}  // namespace rocklab::dic
