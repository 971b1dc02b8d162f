// Small operations on sampled histories that the experiment's join needs.
#pragma once

#include <vector>

namespace rocklab::experiment {

// y at x by linear interpolation in increasing xs; NaN outside [xs.front(), xs.back()].
double Interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x);

// The slope b of the least-squares line y = a + b t (NaN for fewer than 3 points or one t).
double Slope(const std::vector<double>& t, const std::vector<double>& y);

}  // namespace rocklab::experiment
