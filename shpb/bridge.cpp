#include "shpb/bridge.hpp"

namespace rocklab::shpb {

double StrainPerVolt(const GaugeChain& c) {
  const double per_ratio = 1.0 / (c.amplifier_gain * c.excitation_voltage);
  switch (c.bridge) {
    case Bridge::kQuarter:
      return 4.0 * per_ratio / c.gauge_factor;
    case Bridge::kHalf:
      return 2.0 * per_ratio / c.gauge_factor;
    case Bridge::kFull:
      return 2.0 * per_ratio / (c.gauge_factor * (1.0 + c.poisson_ratio));
    case Bridge::kCalibrated:
      break;
  }
  return c.strain_per_volt;
}

}  // namespace rocklab::shpb
