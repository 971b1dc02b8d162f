#include "dic/median_test.hpp"

#include <algorithm>
#include <cmath>

namespace rocklab::dic {

double MedianInPlace(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

double NormalisedMedianResidual(std::vector<double>& neighbours, double x, double eps) {
  const double m = MedianInPlace(neighbours);
  for (double& e : neighbours) e = std::abs(e - m);
  return std::abs(x - m) / (MedianInPlace(neighbours) + eps);
}

}  // namespace rocklab::dic
