// The striker and the incident pulse it sets off, shared by the virtual Split-Hopkinson bar
// (shpb/virtual_bar.hpp) and the DEM's bar around a specimen (dem/bars.hpp): one model, one set
// of keys ([striker]) and one set of defaults.
//
// A striker of length Ls of the bars' material hitting at V sends a strain pulse of amplitude
// V / (2 c0) lasting 2 Ls / c0, here with raised-cosine rise and fall of `rise_time` (the pulse
// shape a pulse shaper gives) and, for a shaper that leaves one, a tail: from where the main
// pulse falls through tail_fraction of its amplitude on, tail_fraction x amplitude x
// exp(-(t - t_f) / tail_time) where that is the larger.
#pragma once

#include "core/config.hpp"

namespace rocklab::shpb {

struct StrikerOptions {
  double length = 0.2;         // m, of the bars' material
  double velocity = 10.0;      // m/s
  double rise_time = 20e-6;    // s, raised-cosine rise (and fall) of the incident pulse
  double tail_fraction = 0.0;  // pulse shaper: the tail's start, fraction of the amplitude
  double tail_time = 100e-6;   // s, pulse shaper: the tail's decay time
  // The pulse's duration 2 Ls / c0 in bars of wave speed c0, without its tail.
  double PulseDuration(double c0) const { return 2.0 * length / c0; }
  static void Describe(core::Schema<StrikerOptions>& s);
};

// The incident strain pulse (compression positive) at time t after its front, in bars of wave
// speed c0.
class StrikerPulse {
 public:
  StrikerPulse(const StrikerOptions& striker, double c0);
  double operator()(double t) const;
  double amplitude() const { return amplitude_; }
  double duration() const { return duration_; }

 private:
  StrikerOptions s_;
  double amplitude_, duration_;
  double tail_from_;  // s, where the tail takes over
};

}  // namespace rocklab::shpb
