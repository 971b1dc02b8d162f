// The virtual Split-Hopkinson bar's 1D rods (dem/bars.hpp) against the wave theory they solve.
#include "dem/bars.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace rocklab::dem {
namespace {

BarOptions Bars() {
  BarOptions b;
  b.youngs_modulus = 200e9;
  b.density = 7850;
  b.diameter = 0.025;
  b.incident_length = 2.0;
  b.transmitted_length = 1.5;
  b.incident_gauge = 1.0;
  b.transmitted_gauge = 0.5;
  return b;
}

// A face pair joined by a spring of stiffness k: F = k (u1 - u2) while in contact.
BarSignals Joined(const BarOptions& bars, const StrikerOptions& striker, double k, double dt,
                  double& peak_force) {
  SplitBar bar(bars, striker, dt);
  double u1 = 0, u2 = 0, force = 0;
  peak_force = 0;
  const double end = 1.5 * striker.PulseDuration(bars.WaveSpeed());
  while (bar.time() < end) {
    bar.Step(force, force);
    u1 += bar.front_velocity() * dt;
    u2 += bar.back_velocity() * dt;
    force = std::max(0.0, k * (u1 - u2));
    peak_force = std::max(peak_force, force);
  }
  RecorderOptions r;
  r.sample_rate = 1.0 / dt;
  return bar.Gauges(r);
}

// Bars in contact (a spring far stiffer than the bars' impedance over a step) pass the pulse
// through unchanged: the transmitted gauge reads the incident pulse (V / 2c for 2 Ls / c, 1D
// wave theory), delayed by the travel between the gauges, and nothing is reflected.
TEST(SplitBar, BarsInContactPassTheWaveThrough) {
  const BarOptions bars = Bars();
  StrikerOptions striker;
  striker.length = 0.3;
  striker.velocity = 10;
  striker.rise_time = 20e-6;
  const double c = bars.WaveSpeed(), dt = 1e-8;
  const double impedance = bars.youngs_modulus * bars.Area() / c;
  double peak = 0;
  const BarSignals s = Joined(bars, striker, 0.5 * impedance / dt, dt, peak);
  const double amplitude = striker.velocity / (2 * c);
  EXPECT_NEAR(peak / (bars.youngs_modulus * bars.Area() * amplitude), 1.0, 1e-3);
  const double delay = (bars.incident_gauge + bars.transmitted_gauge) / c;
  const auto shift = static_cast<std::ptrdiff_t>(std::lround(delay / dt));
  double worst = 0, reflected = 0;
  for (std::size_t k = 0; k < s.time.size(); ++k) {
    // Incident gauge: the pulse alone until it comes back from the far end of the transmitted
    // bar; the transmitted gauge: the same pulse, later.
    const auto j = static_cast<std::ptrdiff_t>(k) + shift;
    if (j < static_cast<std::ptrdiff_t>(s.time.size()) &&
        s.time[k] < 2 * bars.incident_gauge / c + 1e-6) {
      worst = std::max(worst, std::abs(s.transmitted[static_cast<std::size_t>(j)] - s.incident[k]));
    }
    if (s.time[k] > striker.PulseDuration(bars.WaveSpeed()) &&
        s.time[k] < 2 * bars.incident_gauge / c + striker.PulseDuration(bars.WaveSpeed())) {
      reflected = std::max(reflected, std::abs(s.incident[k]));
    }
  }
  EXPECT_LT(worst / amplitude, 2e-3);
  EXPECT_LT(reflected / amplitude, 2e-3);
  // The first-pass pulse at the incident gauge is the striker's: flat at V / 2c.
  const double t_mid = 0.5 * striker.PulseDuration(bars.WaveSpeed());
  const auto mid = static_cast<std::size_t>(std::lround((t_mid + 50e-6) / dt));
  EXPECT_NEAR(s.incident[mid] / amplitude, 1.0, 1e-12);
}

// A free incident face (nothing in contact) reflects the pulse whole with its sign reversed:
// the faces' velocity is twice the particle velocity of the wave, and nothing is transmitted.
TEST(SplitBar, AFreeFaceReflectsThePulseInTension) {
  const BarOptions bars = Bars();
  StrikerOptions striker;
  striker.velocity = 8;
  const double c = bars.WaveSpeed(), dt = 2e-8;
  SplitBar bar(bars, striker, dt);
  double fastest = 0;
  while (bar.time() < striker.PulseDuration(bars.WaveSpeed())) {
    bar.Step(0, 0);
    fastest = std::max(fastest, bar.front_velocity());
  }
  EXPECT_NEAR(fastest, striker.velocity, 1e-9);  // 2 c (V / 2c)
  RecorderOptions r;
  r.sample_rate = 5e6;
  const BarSignals s = bar.Gauges(r);
  const double amplitude = striker.velocity / (2 * c);
  const double t_reflected =
      2 * bars.incident_gauge / c + 0.5 * striker.PulseDuration(bars.WaveSpeed());
  const auto k =
      static_cast<std::size_t>(std::lround((t_reflected + r.pre_trigger) * r.sample_rate));
  EXPECT_NEAR(s.incident[k] / amplitude, -1.0, 1e-9);
  EXPECT_EQ(*std::max_element(s.transmitted.begin(), s.transmitted.end()), 0.0);
}

// An aluminium transmitted bar ([bars.transmitted], the reduction's own override) in contact
// with the steel incident bar: 1D wave theory at a junction of impedances Z = E A / c gives the
// transmitted force 2 Z2 / (Z1 + Z2) of the incident one and the reflected strain
// (Z2 - Z1) / (Z1 + Z2) of it (in tension: the softer bar gives way), each read mid-pulse.
TEST(SplitBar, ATransmittedBarOfAnotherMaterialTakesItsImpedanceShare) {
  BarOptions bars = Bars();
  bars.transmitted = shpb::BarOverride{};
  bars.transmitted->youngs_modulus = 70e9;
  bars.transmitted->density = 2700;
  const shpb::BarOptions in = bars.Incident(), out = bars.Transmitted();
  const double z1 = in.AxialStiffness() / in.WaveSpeed();
  const double z2 = out.AxialStiffness() / out.WaveSpeed();
  StrikerOptions striker;
  striker.length = 0.3;
  striker.velocity = 10;
  striker.rise_time = 20e-6;
  const double dt = 1e-8;
  double peak = 0;
  const BarSignals s = Joined(bars, striker, 0.5 * std::min(z1, z2) / dt, dt, peak);
  const double amplitude = striker.velocity / (2 * in.WaveSpeed());
  const double t_mid = 0.5 * striker.PulseDuration(in.WaveSpeed());
  const auto At = [&](double t) {  // the record (0: the incident front at its gauge) at t
    return static_cast<std::size_t>(std::lround((t + 50e-6) / dt));
  };
  const double transmitted_force = s.transmitted[At(t_mid + bars.incident_gauge / in.WaveSpeed() +
                                                    bars.transmitted_gauge / out.WaveSpeed())] *
                                   out.AxialStiffness();
  EXPECT_NEAR(transmitted_force / (in.AxialStiffness() * amplitude), 2 * z2 / (z1 + z2), 2e-3);
  const double reflected = s.incident[At(t_mid + 2 * bars.incident_gauge / in.WaveSpeed())];
  EXPECT_NEAR(reflected / amplitude, (z2 - z1) / (z1 + z2), 2e-3);
}

}  // namespace
}  // namespace rocklab::dem
