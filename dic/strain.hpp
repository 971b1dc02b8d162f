// Strains from DIC displacements by local least squares (Pan et al., "Full-field strain
// measurement using a two-dimensional Savitzky-Golay digital differentiator in digital image
// correlation", Optical Engineering 46 (2007) 033601).
//
// On a regular grid of points (cols x rows, spacing `step` px) a plane u = a + b x + c y is
// fitted to the valid points of the (2 window + 1)^2 neighbourhood of each point; its slopes are
// the displacement gradients, and the strain of `measure` follows (StrainOf); Green-Lagrange:
//   exx = ux + (ux^2 + vx^2)/2, eyy = vy + (uy^2 + vy^2)/2, exy = (uy + vx + ux uy + vx vy)/2.
// A point with fewer than 6 valid neighbours, or an invalid point, gets no strain (valid = 0).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/config.hpp"

namespace rocklab::dic {

// What a strain field holds, from the displacement gradient F = I + grad u:
// green_lagrange E = (F^T F - I) / 2; engineering (small strain) (grad u + grad u^T) / 2, which
// reads a rigid rotation as strain; logarithmic (Hencky) ln(sqrt(F^T F)), ln of the stretches
// along the principal directions (what a bar's true strain is). Shear as the tensor component.
enum class StrainMeasure { kGreenLagrange, kEngineering, kLogarithmic };

// {exx, eyy, exy} of `measure` from the displacement gradients.
std::array<double, 3> StrainOf(double ux, double uy, double vx, double vy, StrainMeasure measure);

struct StrainField {
  std::vector<double> exx, eyy, exy, e1, e2;  // e1 >= e2 principal strains
  std::vector<std::uint8_t> valid;
};

StrainField LocalStrain(int cols, int rows, double step, const std::vector<double>& u,
                        const std::vector<double>& v, const std::vector<std::uint8_t>& valid,
                        int window, StrainMeasure measure = StrainMeasure::kGreenLagrange);

}  // namespace rocklab::dic

template <>
struct rocklab::core::EnumNames<rocklab::dic::StrainMeasure> {
  static constexpr std::array<std::pair<rocklab::dic::StrainMeasure, std::string_view>, 3> kValues{
      {{rocklab::dic::StrainMeasure::kGreenLagrange, "green_lagrange"},
       {rocklab::dic::StrainMeasure::kEngineering, "engineering"},
       {rocklab::dic::StrainMeasure::kLogarithmic, "logarithmic"}}};
};

namespace rocklab::dic {}  // namespace rocklab::dic
