// Synthetic speckle images with known displacement fields (ground truth for DIC).
//
// The pattern is analytic: random Gaussian dots, I(X) = b + c (1 - exp(-sum_k g_k(X))) with
// g_k(X) = exp(-|X - X_k|^2 / (2 s^2)), defined at every real position X of the reference
// (material) coordinates. A deformed frame with displacement u(X) shows at pixel x the material
// point X that solves x = X + u(X) (fixed-point iteration), so deformed frames are rendered
// exactly, never interpolated from the reference. Each pixel averages supersample^2 points of
// its area (a camera pixel integrates light), then Gaussian noise and quantisation to the bit
// depth are applied.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "dic/image.hpp"

namespace rocklab::dic {

struct SpeckleOptions {
  int width = 256;               // px
  int height = 256;              // px
  int bit_depth = 8;             // 8 or 16 bits per sample in the written file
  double full_scale = 255.0;     // grey level of intensity 1 (4095 for a 12-bit camera)
  double dot_sigma = 1.6;        // px, Gaussian dot size s
  double density = 0.45;         // dots per area of a (3 s)^2 square
  double background = 0.85;      // intensity between dots (0..1)
  double contrast = -0.7;        // intensity change under a dot (dark dots: negative)
  int supersample = 4;           // sub-samples per pixel side
  double noise = 0.0;            // grey levels, standard deviation
  std::uint64_t seed = 1;
};

// u(X, Y) in px, as a function of reference coordinates.
using DisplacementField = std::function<std::array<double, 2>(double x, double y)>;

class SpecklePattern {
 public:
  explicit SpecklePattern(const SpeckleOptions& options, double margin = 50.0);
  // Intensity (0..1) at material position (x, y).
  double Intensity(double x, double y) const;
  // The frame showing the pattern displaced by u; `frame` selects the noise stream.
  Image Render(const DisplacementField& u, std::uint64_t frame = 0) const;

 private:
  SpeckleOptions o_;
  double cell_;
  double origin_;
  int cols_;
  int rows_;
  std::vector<std::vector<std::array<double, 2>>> cells_;
};

// Displacement fields about the point (cx, cy).
DisplacementField Translation(double ux, double uy);
DisplacementField Rotation(double angle_rad, double cx, double cy);
DisplacementField HomogeneousStrain(double exx, double eyy, double exy, double cx, double cy);
DisplacementField Sinusoid(double amplitude, double wavelength);

}  // namespace rocklab::dic
