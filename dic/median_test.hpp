// The normalised median test of Westerweel and Scarano (2005), as PIV codes screen vectors: a
// value against the median of its neighbours' values, over the median of their own departures
// from that median plus eps (the measurement's noise floor, here 0.1 px). Above 2 the value
// is no neighbour of its neighbours' field.
#pragma once

#include <cstddef>
#include <vector>

namespace rocklab::dic {

// The median of v (the upper one of an even count); reorders v.
double MedianInPlace(std::vector<double>& v);

// The residual |x - m| / (median |n_i - m| + eps), m = median n_i; reorders `neighbours`.
double NormalisedMedianResidual(std::vector<double>& neighbours, double x, double eps = 0.1);

// Calls f(q, di, dj) for each in-grid 3 x 3 neighbour q of grid point (i, j), itself excluded.
template <class F>
void ForEachNeighbour(int cols, int rows, int i, int j, F&& f) {
  for (int b = -1; b <= 1; ++b) {
    for (int a = -1; a <= 1; ++a) {
      const int ii = i + a, jj = j + b;
      if ((a == 0 && b == 0) || ii < 0 || jj < 0 || ii >= cols || jj >= rows) continue;
      f(static_cast<std::size_t>(jj) * static_cast<std::size_t>(cols) +
            static_cast<std::size_t>(ii),
        a, b);
    }
  }
}

}  // namespace rocklab::dic
