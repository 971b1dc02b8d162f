// Moving a bar pulse from one cross-section to another, with or without dispersion.
//
// In a bar of radius a the first Pochhammer-Chree mode carries each frequency f at its own phase
// velocity c_p(f) (shpb/pochhammer_chree.hpp), so a pulse recorded at a gauge is not the pulse
// at the specimen face: its high frequencies lag. Propagate shifts every Fourier component of a
// segment by its own travel time z / c_p(f) (z > 0: along the direction of travel, a delay;
// z < 0: back, an advance), the phase correction of Follansbee & Frantz (1983) and Gong et al.
// (1990). Without a table every frequency travels at c0, which is a plain (sub-sample exact)
// time shift.
//
// The amplitude correction of Tyas & Pope (2005) goes with it where asked (`shape`): a gauge
// reads the first mode's surface strain, while the force the section carries is E A M1 M2
// times it (shpb/pochhammer_chree.hpp). kGaugeToSection multiplies each component by M1 M2,
// kSectionToGauge divides by it (the virtual bar's gauges); above the table's force cutoff
// (M1 M2 = 1.25, short of the surface strain's node where it diverges) both hold the cutoff's
// factor, so noise there is amplified by 1.25 at most and a sharp feature keeps its content.
//
// The output is sampled on the input grid moved by `grid_shift` seconds (the caller picks a
// whole number of samples near z / c0, so only the remainder and the dispersive part are
// applied as phases and nothing has to be interpolated).
#pragma once

#include <span>
#include <vector>

#include "shpb/pochhammer_chree.hpp"

namespace rocklab::shpb {

enum class ModeShape { kNone, kGaugeToSection, kSectionToGauge };

struct BarWave {
  double c0 = 0.0;                            // m/s, bar wave speed
  double radius = 0.0;                        // m
  const PhaseVelocityTable* table = nullptr;  // nullptr: no dispersion
};

std::vector<double> Propagate(std::span<const double> signal, double dt, double distance,
                              double grid_shift, const BarWave& bar,
                              ModeShape shape = ModeShape::kNone);

// The factor kGaugeToSection / kSectionToGauge applies at x = f a / c0 (1 for kNone).
double ModeShapeFactor(const PhaseVelocityTable& table, double x, ModeShape shape);

}  // namespace rocklab::shpb
