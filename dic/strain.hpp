// Strains from DIC displacements by local least squares (Pan et al., "Full-field strain
// measurement using a two-dimensional Savitzky-Golay digital differentiator in digital image
// correlation", Optical Engineering 46 (2007) 033601).
//
// On a regular grid of points (cols x rows, spacing `step` px) a plane u = a + b x + c y is
// fitted to the valid points of the (2 window + 1)^2 neighbourhood of each point; its slopes are
// the displacement gradients. Green-Lagrange strains follow:
//   exx = ux + (ux^2 + vx^2)/2, eyy = vy + (uy^2 + vy^2)/2, exy = (uy + vx + ux uy + vx vy)/2.
// A point with fewer than 6 valid neighbours, or an invalid point, gets no strain (valid = 0).
#pragma once

#include <cstdint>
#include <vector>

namespace rocklab::dic {

struct StrainField {
  std::vector<double> exx, eyy, exy, e1, e2;  // e1 >= e2 principal strains
  std::vector<std::uint8_t> valid;
};

StrainField LocalStrain(int cols, int rows, double step, const std::vector<double>& u, const std::vector<double>& v,
                        const std::vector<std::uint8_t>& valid, int window);

}  // namespace rocklab::dic
