// The readings of a compression curve, shared by the lab's tests (shpb/static_analysis) and the
// DEM's (dem/scene), so that a simulated and a measured specimen are read by one definition.
//
// From stress sigma, axial strain eps_ax and lateral strain eps_lat (compression positive, so a
// bulging specimen has eps_lat < 0), on the loading branch up to the peak:
// - Young's modulus as the tangent at 50 % of the peak (least-squares slope over
//   50 % +- tangent_width / 2), the secant to 50 % of the peak, and the average over linear_range;
// - Poisson's ratio -d(eps_lat)/d(eps_ax) over linear_range;
// - volumetric strain eps_v = eps_ax + 2 eps_lat; crack-damage stress at its reversal (largest
//   eps_v, on running means over the samples within 1 % of the peak stress);
// - crack-initiation stress where the crack volumetric strain
//   eps_cv = eps_v - (1 - 2 nu) sigma / E (Martin & Chandler 1994) leaves its linear-range level
//   for good.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace rocklab::rock {

struct CurveWindows {
  std::array<double, 2> linear_range = {0.3, 0.6};  // fractions of the peak: average modulus, nu
  double tangent_width = 0.1;                       // fraction of the peak around 50 %
};

struct UctCurve {
  std::vector<double> stress, axial_strain, lateral_strain, volumetric_strain,
      crack_volumetric_strain;
  double peak_stress = 0.0;  // Pa, sigma_c
  double strain_at_peak = 0.0;
  double tangent_modulus = 0.0;  // Pa, at 50 % of the peak
  double secant_modulus = 0.0;   // Pa, to 50 % of the peak
  double average_modulus = 0.0;  // Pa, over linear_range
  double poisson_ratio = 0.0;
  std::optional<double> crack_initiation_stress;  // Pa
  std::optional<double> crack_damage_stress;      // Pa
  std::vector<std::string> notes;
};

struct WindowFit {
  double slope = 0.0;
  std::size_t points = 0;
};

// Least-squares slope of y on x over the samples 0..last whose stress lies in [lo, hi].
WindowFit WindowSlope(const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& stress, std::size_t last, double lo, double hi);
// InputError unless the fit had at least 3 samples (`what` names the reading).
void RequireWindowPoints(const WindowFit& fit, const char* what, double lo, double hi);
// Index of the largest stress; InputError for a record of under 10 samples or a peak within its
// first 5 (`test` names the test in the message).
std::size_t LoadingPeak(const std::vector<double>& stress, const char* test);

UctCurve AnalyseUctCurve(std::vector<double> stress, std::vector<double> axial,
                         std::vector<double> lateral, const CurveWindows& windows);

}  // namespace rocklab::rock
