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
  int width = 256;            // px
  int height = 256;           // px
  int bit_depth = 8;          // 8 or 16 bits per sample in the written file
  double full_scale = 255.0;  // grey level of intensity 1 (4095 for a 12-bit camera)
  double dot_sigma = 1.6;     // px, Gaussian dot size s
  double density = 0.45;      // dots per area of a (3 s)^2 square
  double background = 0.85;   // intensity between dots (0..1)
  double contrast = -0.7;     // intensity change under a dot (dark dots: negative)
  int supersample = 4;        // sub-samples per pixel side
  double noise = 0.0;         // grey levels, standard deviation
  std::uint64_t seed = 1;
};

// u(X, Y) in px, as a function of reference coordinates.
using DisplacementField = std::function<std::array<double, 2>(double x, double y)>;

// A straight crack along the vertical line x = `x` for y0 <= Y <= y1 (reference coordinates)
// whose faces have moved `opening` px apart: material left of the line moves by -opening/2,
// right of it by +opening/2 (on top of the continuous field); the gap shows `intensity`.
struct CrackOpening {
  double x = 0.0;             // px
  double y0 = 0.0, y1 = 0.0;  // px
  double opening = 0.0;       // px
  double intensity = 0.1;     // 0..1, what the camera sees in the gap (a dark crack)
  // The jump of the material at reference position (X, Y): -opening/2, 0 or +opening/2.
  double Jump(double x_ref, double y_ref) const {
    if (opening <= 0.0 || y_ref < y0 || y_ref > y1) return 0.0;
    return x_ref < x ? -0.5 * opening : 0.5 * opening;
  }
};

class SpecklePattern {
 public:
  explicit SpecklePattern(const SpeckleOptions& options, double margin = 50.0);
  // Intensity (0..1) at material position (x, y).
  double Intensity(double x, double y) const;
  // The frame showing the pattern displaced by u (and split by `crack` if given); `frame`
  // selects the noise stream.
  Image Render(const DisplacementField& u, std::uint64_t frame = 0,
               const CrackOpening* crack = nullptr) const;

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

// Plane-stress elastic field of a disc of `radius` px centred at (cx, cy) under two opposite
// point loads along its vertical diameter (the Brazilian test): the Flamant solution of each
// load plus a uniform biaxial tension P / (pi R) (Timoshenko & Goodier, Theory of Elasticity,
// section 41). Per load, in polar coordinates (r, theta) about the load point with theta from
// the load's inward direction and k = P / (pi E):
//   u_r = -k [2 cos(theta) ln(r / R) + (1 - nu) theta sin(theta)],
//   u_theta = k [2 sin(theta) ln(r / R) - (1 - nu) theta cos(theta) + (1 + nu) sin(theta)].
// The load is given as the strain sigma_t / E of the centre's tensile stress
// sigma_t = 2 P / (pi D t); the centre does not move.
DisplacementField BrazilianDisc(double cx, double cy, double radius, double tensile_strain,
                                double poisson);

}  // namespace rocklab::dic
