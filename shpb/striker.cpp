#include "shpb/striker.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rocklab::shpb {

void StrikerOptions::Describe(core::Schema<StrikerOptions>& s) {
  s.Field("length", &StrikerOptions::length, "striker length (of the bars' material)")
      .Unit("m")
      .Above(0);
  s.Field("velocity", &StrikerOptions::velocity, "striker impact speed").Unit("m/s").Above(0);
  s.Field("rise_time", &StrikerOptions::rise_time,
          "raised-cosine rise and fall of the incident pulse (a pulse shaper's)")
      .Unit("s")
      .Min(0);
  s.Field("tail_fraction", &StrikerOptions::tail_fraction,
          "pulse shaper: the tail after the pulse, fraction of its amplitude")
      .Min(0)
      .Below(1);
  s.Field("tail_time", &StrikerOptions::tail_time,
          "pulse shaper: the tail's exponential decay time")
      .Unit("s")
      .Above(0);
}

StrikerPulse::StrikerPulse(const StrikerOptions& striker, double c0)
    : s_(striker), amplitude_(striker.velocity / (2.0 * c0)), duration_(striker.PulseDuration(c0)) {
  const double rise = s_.rise_time, f = s_.tail_fraction;
  tail_from_ =
      rise > 0 ? duration_ - rise * std::acos(2.0 * f - 1.0) / std::numbers::pi : duration_;
}

double StrikerPulse::operator()(double t) const {
  double out = 0.0;
  if (t > 0 && t < duration_) {
    const double rise = s_.rise_time;
    double shape = 1.0;
    if (rise > 0 && t < rise) shape = 0.5 * (1.0 - std::cos(std::numbers::pi * t / rise));
    if (rise > 0 && t > duration_ - rise)
      shape = 0.5 * (1.0 - std::cos(std::numbers::pi * (duration_ - t) / rise));
    out = amplitude_ * shape;
  }
  if (s_.tail_fraction > 0 && t > tail_from_)
    out = std::max(out, amplitude_ * s_.tail_fraction * std::exp(-(t - tail_from_) / s_.tail_time));
  return out;
}

}  // namespace rocklab::shpb
