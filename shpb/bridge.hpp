// Strain-gauge bridges: recorder volts to gauge strain and back.
//
// With bridge ratio r = V / (G V_ex) (the recorded voltage V, amplifier gain G, excitation V_ex)
// and gauge factor GF, the linear bridge relations are
//   quarter (one active gauge):                     eps = 4 r / GF
//   half    (two axial gauges on opposite sides):   eps = 2 r / GF
//   full    (two axial + two Poisson gauges):       eps = 2 r / (GF (1 + nu))
//   calibrated: eps = k V with a factor k (strain per volt) from a calibration.
// The half-bridge form is the one LANL's HopPyBar uses for its bars.
#pragma once

#include <optional>

#include "core/config.hpp"

namespace rocklab::shpb {

enum class Bridge { kQuarter, kHalf, kFull, kCalibrated };

// The gauge chain of one channel.
struct GaugeChain {
  Bridge bridge = Bridge::kHalf;
  double gauge_factor = 2.0;        // -
  double excitation_voltage = 1.0;  // V
  double amplifier_gain = 1.0;      // -
  double strain_per_volt = 0.0;     // 1/V, for Bridge::kCalibrated
  double poisson_ratio = 0.3;       // of the bar, for Bridge::kFull
};

// Strain per recorded volt of the chain (the factor k in eps = k V).
double StrainPerVolt(const GaugeChain& chain);

}  // namespace rocklab::shpb

template <>
struct rocklab::core::EnumNames<rocklab::shpb::Bridge> {
  static constexpr std::array<std::pair<rocklab::shpb::Bridge, std::string_view>, 4> kValues{
      {{rocklab::shpb::Bridge::kQuarter, "quarter"},
       {rocklab::shpb::Bridge::kHalf, "half"},
       {rocklab::shpb::Bridge::kFull, "full"},
       {rocklab::shpb::Bridge::kCalibrated, "calibrated"}}};
};
