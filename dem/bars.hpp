// The virtual Split-Hopkinson bar around a DEM specimen: the incident and the transmitted bar as
// 1D elastic rods, solved exactly by characteristics, coupled to the specimen through their
// rigid end faces (the scene's platens).
//
// Strains are compression positive; f is a wave running towards +x (from the striker end of the
// incident bar to the specimen, and from the specimen to the far end of the transmitted bar), g
// one running back; a wave's particle velocity is c f (resp. -c g), its force E A f. On the face
// clock (t = 0: the incident front reaches the specimen), with the faces' forces F1 (incident
// side) and F2 (transmitted side) from the specimen's contacts, and each bar's own wave speed c
// and axial stiffness E A (a transmitted bar of another material has its own):
//   incident bar, length L1:     f1(t) = P(t) - g1(t - 2 L1 / c1)   (a free striker end reflects)
//                                g1(t) = F1(t) / (E A)1 - f1(t),    v1 = c1 (f1 - g1) into the
//                                specimen
//   transmitted bar, length L2:  g2(t) = -f2(t - 2 L2 / c2)         (a free far end reflects)
//                                f2(t) = F2(t) / (E A)2 - g2(t),    v2 = c2 (f2 - g2) away from it
// P is the striker's pulse (shpb/striker.hpp): amplitude V / (2 c) for 2 Ls / c (a striker of the
// incident bar's material), with raised-cosine rise and fall of `rise_time` and a shaper's tail.
// A gauge d from the face reads f(t + d / c) + g(t - d / c) on the incident bar, f(t - d / c) +
// g(t + d / c) on the transmitted one. The histories are kept once a step (O(1) a step: the bars
// cost nothing beside the specimen); after the run the faces are free (a failed specimen carries
// nothing), so the record can run on past the simulation.
#pragma once

#include <vector>

#include "core/config.hpp"
#include "shpb/config.hpp"
#include "shpb/striker.hpp"

namespace rocklab::dem {

// The bars as the reduction describes them (shpb::BarOptions: material, diameter, a measured wave
// speed, a transmitted bar of its own), with what the 1D rods add: the bars' lengths and where
// their gauges sit. A scene that sets none is between 25 mm steel bars.
struct BarOptions : shpb::BarOptions {
  BarOptions();
  double incident_length = 2.0;     // m
  double transmitted_length = 2.0;  // m
  double incident_gauge = 1.0;      // m from the specimen face
  double transmitted_gauge = 0.5;   // m from the specimen face
  static void Describe(core::Schema<BarOptions>& s);
};

// The striker and its pulse: one model with the virtual bar of shpb/ (shpb/striker.hpp).
using shpb::StrikerOptions;

struct RecorderOptions {
  double sample_rate = 10e6;   // Hz
  double pre_trigger = 50e-6;  // s before the incident front reaches its gauge
  double duration = 0.0;       // s, whole record; 0: until the reflected pulse has passed its gauge
  static void Describe(core::Schema<RecorderOptions>& s);
};

// The gauges' strains as an oscilloscope would store them (compression positive), on the
// recorder clock: 0 when the incident front passes its gauge.
struct BarSignals {
  std::vector<double> time, incident, transmitted;
};

class SplitBar {
 public:
  SplitBar(const BarOptions& bars, const StrikerOptions& striker, double dt);
  // One step from t = steps x dt: the faces' forces (N, compression positive) of the last step
  // give the faces' velocities for the next.
  void Step(double front_force, double back_force);
  double front_velocity() const { return v1_; }  // m/s, the incident bar's face into the specimen
  double back_velocity() const { return v2_; }   // m/s, the transmitted bar's face away from it
  double time() const { return static_cast<double>(g1_.size()) * dt_; }
  // The face clock's time at which the recorder's 0 falls (the incident gauge's travel time).
  double RecorderOffset() const { return -bars_.incident_gauge / c1_; }
  BarSignals Gauges(const RecorderOptions& recorder) const;
  // The waves at the faces at face time t (strain).
  double IncidentAtFace(double t) const;
  double ReflectedAtFace(double t) const;
  double TransmittedAtFace(double t) const;

 private:
  double TransmittedBack(double t) const;  // g2 at the face
  // A per-step history at time t (linear between steps; 0 before the start).
  double At(const std::vector<double>& h, double t) const;

  BarOptions bars_;
  shpb::StrikerPulse pulse_;
  double dt_ = 0;
  double c1_ = 0, ea1_ = 0;      // the incident bar's wave speed and axial stiffness E A
  double c2_ = 0, ea2_ = 0;      // the transmitted bar's
  std::vector<double> g1_, f2_;  // per step
  double v1_ = 0, v2_ = 0;
};

}  // namespace rocklab::dem
