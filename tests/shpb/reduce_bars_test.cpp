// The reduction on the lab's harder records: shaped pulses, two gauges a bar, clipped and loose
// gauges, spikes before the foot, delayed channels, the absorbed energy, a transmitted bar of its
// own, and the amplitude correction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "shpb/dispersion.hpp"
#include "shpb/reduce.hpp"
#include "tests/shpb/reduce_support.hpp"

namespace rocklab::shpb {
namespace {

using namespace reduce_test;  // NOLINT: the shared fixtures of the reduction tests

double TruthLoadingRate(const VirtualTest& truth) {
  const std::vector<double>& stress = truth.stress;
  const auto ip =
      static_cast<std::size_t>(std::max_element(stress.begin(), stress.end()) - stress.begin());
  std::size_t a = ip;
  while (a > 0 && stress[a - 1] >= 0.5 * stress[ip]) --a;
  double sum = 0;
  for (std::size_t j = a; j <= ip; ++j) sum += truth.strain_rate[j];
  return sum / static_cast<double>(ip - a + 1);
}

// A shaped pulse (a 50 us rise and a tail of a quarter of the amplitude decaying over 200 us, as
// a copper shaper leaves) read by two gauges a bar on opposite sides of a bent bar.
SynthConfig ShapedTwoGauges() {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  c.striker.rise_time = 50e-6;
  c.striker.tail_fraction = 0.25;
  c.striker.tail_time = 200e-6;
  c.recorder.duration = 1.6e-3;
  const auto gauge = [](BarSide bar, const char* column, double bending) {
    VirtualGaugeOptions g;
    g.bar = bar;
    g.column = column;
    g.bending = bending;
    return g;
  };
  c.recorder.gauge = {
      gauge(BarSide::kIncident, "inc_a", 0.03), gauge(BarSide::kIncident, "inc_b", -0.03),
      gauge(BarSide::kTransmitted, "tr_a", 0.04), gauge(BarSide::kTransmitted, "tr_b", -0.04)};
  return c;
}

// Issue 20's Must-show: the virtual bar with a shaped pulse and two gauges a bar reduces within
// 1 % (peak) and 3 % (mean strain rate over the loading) of its truth; the bending cancels in the
// mean, and the spread between the gauges is reported without a warning.
TEST(ReduceRoundTrip, ShapedPulseWithTwoGaugesABar) {
  const RoundTrip r = VirtualRoundTrip(ShapedTwoGauges());
  EXPECT_LT(Rel(r.result.peak_stress, r.true_scalars["peak_stress_Pa"]), 0.01)
      << r.result.peak_stress;
  EXPECT_LT(Rel(r.result.strain_rate_mean_loading, TruthLoadingRate(r.truth)), 0.03)
      << r.result.strain_rate_mean_loading;
  ASSERT_EQ(r.result.gauges.size(), 4u);
  ASSERT_TRUE(r.result.gauge_spread_incident && r.result.gauge_spread_transmitted);
  // Each gauge departs from the mean by its bending, 3 % and 4 % of the strain: an RMS over the
  // pulse window (a third of the peak's, with the shaper's tail in it) of about 1 %.
  EXPECT_GT(*r.result.gauge_spread_incident, 0.005);
  EXPECT_LT(*r.result.gauge_spread_incident, 0.03);
  EXPECT_LT(*r.result.gauge_spread_transmitted, 0.04);
  EXPECT_TRUE(r.result.warnings.empty()) << r.result.warnings[0];
}

// A gauge 0.6 m from the specimen: the shaper's tail still runs when the reflection returns
// 238 us after the pulse's start. The window ends at the return (it was refused before), said in
// a note, and the reading stays within 1 %.
TEST(ReduceRoundTrip, AShapersTailPastTheReflectionIsCutThere) {
  SynthConfig c = ShapedTwoGauges();
  c.gauges.incident_distance = 0.6;
  const RoundTrip r = VirtualRoundTrip(c);
  EXPECT_LT(Rel(r.result.peak_stress, r.true_scalars["peak_stress_Pa"]), 0.01)
      << r.result.peak_stress;
  const bool noted =
      std::any_of(r.result.notes.begin(), r.result.notes.end(),
                  [](const std::string& n) { return n.find("tail") != std::string::npos; });
  EXPECT_TRUE(noted);
}

// One transmitted gauge of two clipped by its recorder range (at 60 % of the pulse): left out of
// the average, said in a warning naming it, and the other reads the truth. Both clipped: refused,
// naming the gauge and its limit.
TEST(ReduceRoundTrip, AClippedGaugeIsLeftOutWhileAnotherRemains) {
  SynthConfig c = ShapedTwoGauges();
  for (VirtualGaugeOptions& g : c.recorder.gauge) g.bending = 0;
  const std::vector<double> tr_a = RunVirtualTest(c).gauges[2].second;
  const double limit = 0.6 * *std::max_element(tr_a.begin(), tr_a.end());
  c.recorder.gauge[3].range = limit;
  const RoundTrip r = VirtualRoundTrip(c);
  EXPECT_LT(Rel(r.result.peak_stress, r.true_scalars["peak_stress_Pa"]), 0.01)
      << r.result.peak_stress;
  ASSERT_FALSE(r.result.warnings.empty());
  EXPECT_NE(r.result.warnings[0].find("'tr_b' clipped"), std::string::npos) << r.result.warnings[0];
  EXPECT_NE(r.result.warnings[0].find("left out"), std::string::npos) << r.result.warnings[0];
  c.recorder.gauge[2].range = limit;
  const std::string m = ErrorText([&] { VirtualRoundTrip(c); });
  EXPECT_NE(m.find("clipped"), std::string::npos) << m;
  EXPECT_NE(m.find("'tr_"), std::string::npos) << m;
}

// A gauge that came loose (it reads 60 % of the strain) is warned about by name; masked with
// use = false, the other gauge reads the truth without a warning.
TEST(ReduceRoundTrip, ALooseGaugeIsWarnedAndCanBeMasked) {
  SynthConfig c = ShapedTwoGauges();
  for (VirtualGaugeOptions& g : c.recorder.gauge) g.bending = 0;
  c.recorder.gauge[1].sensitivity = 0.6;
  const RoundTrip loose = VirtualRoundTrip(c);
  ASSERT_FALSE(loose.result.warnings.empty());
  EXPECT_NE(loose.result.warnings[0].find("'inc_b'"), std::string::npos)
      << loose.result.warnings[0];
  const RoundTrip masked =
      VirtualRoundTrip(c, [](ShpbConfig& cfg) { cfg.signals.gauge[1].use = false; });
  EXPECT_TRUE(masked.result.warnings.empty()) << masked.result.warnings[0];
  EXPECT_LT(Rel(masked.result.peak_stress, masked.true_scalars["peak_stress_Pa"]), 0.01)
      << masked.result.peak_stress;
}

// A trigger spike in the pre-trigger (one sample at twice the pulse) and a noise burst of 8
// samples at 30 % of the pulse 20 us before its foot: neither is taken for the pulse nor for the
// noise level (they were refused as 'no transmitted pulse' before).
TEST(ReduceRoundTrip, ASpikeAndABurstBeforeTheFootAreNotThePulse) {
  const SynthConfig c = Base(SpecimenKind::kCylinder);
  const double amplitude = c.striker.velocity / (2.0 * c.bars.WaveSpeed());
  const auto at = [&](double t) {
    return static_cast<std::size_t>(
        std::llround((t + c.recorder.pre_trigger) * c.recorder.sample_rate));
  };
  const RoundTrip r = VirtualRoundTrip(c, {}, [&](VirtualTest& v) {
    v.incident[at(-70e-6)] += 2 * amplitude;
    for (std::size_t k = 0; k < 8; ++k) v.incident[at(-20e-6) + k] += 0.3 * amplitude;
  });
  EXPECT_LT(Rel(r.result.peak_stress, r.true_scalars["peak_stress_Pa"]), 0.01)
      << r.result.peak_stress;
  EXPECT_LT(r.result.incident_noise, 3 * c.recorder.noise);
  EXPECT_GT(r.result.incident_window.start, -20e-6);
}

// A transmitted channel delayed by 20 us (a trigger or cable delay): onset alignment moves the
// transmitted window by those 20 us to one sample against the same record undelayed, and reads
// what it reads on that record (an onset is a pulse shape's, so onset alignment of an undelayed
// record is not the geometry's: docs/shpb.md); left unaligned, the front and back forces
// disagree and a warning says so.
TEST(ReduceRoundTrip, OnsetAlignmentRecoversAChannelDelay) {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  VirtualGaugeOptions incident, transmitted;
  incident.column = "incident";
  transmitted.bar = BarSide::kTransmitted;
  transmitted.column = "transmitted";
  c.recorder.gauge = {incident, transmitted};
  const auto onset = [](ShpbConfig& cfg) { cfg.analysis.alignment = Alignment::kOnset; };
  const RoundTrip plain = VirtualRoundTrip(c, onset);
  c.recorder.gauge[1].delay = 20e-6;
  const RoundTrip delayed = VirtualRoundTrip(c, onset);
  const double dt = 1.0 / c.recorder.sample_rate;
  EXPECT_NEAR(delayed.result.transmitted_shift - plain.result.transmitted_shift, 20e-6, dt);
  EXPECT_LT(Rel(delayed.result.peak_stress, plain.result.peak_stress), 0.005)
      << delayed.result.peak_stress;
  EXPECT_LT(Rel(delayed.result.strain_at_peak, plain.result.strain_at_peak), 0.01)
      << delayed.result.strain_at_peak;
  EXPECT_TRUE(delayed.result.equilibrium_ok);
  const auto foot = [](ShpbConfig& cfg) { cfg.analysis.alignment = Alignment::kFoot; };
  const double by_foot = VirtualRoundTrip(c, foot).result.transmitted_shift;
  c.recorder.gauge[1].delay = 0;
  EXPECT_NEAR(by_foot - VirtualRoundTrip(c, foot).result.transmitted_shift, 20e-6,
              3 * dt);  // a noise-band crossing: noisier
  c.recorder.gauge[1].delay = 20e-6;
  const RoundTrip geometry = VirtualRoundTrip(c);
  EXPECT_FALSE(geometry.result.equilibrium_ok) << geometry.result.equilibrium_ratio_loading;
  EXPECT_GT(Rel(geometry.result.strain_at_peak, geometry.true_scalars["strain_at_peak"]), 0.05)
      << "a 20 us delay unaligned";
}

// The energy the specimen takes up to its peak, W_i - W_r - W_t from the face waves, is the work
// of the face forces on it, A_s l integral sigma d eps from the truth (the massless specimen of the
// virtual bar stores or dissipates all of it), within 3 %, the strain's own tolerance (the energy
// is the integral of the stress over the strain, and 2 eps_t (eps_i - eps_t) carries the rate's
// error); the elastic one gives back all it took
// once the pulse has passed (what is left over the window is under 2 % of the incident's).
TEST(Reduce, AbsorbedEnergyIsTheSpecimensWork) {
  const SynthConfig c = Base(SpecimenKind::kCylinder);
  const RoundTrip r = VirtualRoundTrip(c);
  const double work = TruthWorkUpTo(r, r.result.time_of_peak);
  const double area = 0.25 * 3.14159265358979323846 * c.specimen.diameter * c.specimen.diameter;
  EXPECT_LT(Rel(r.result.energy_absorbed_to_peak, work), 0.03)
      << r.result.energy_absorbed_to_peak << " J against " << work;
  EXPECT_NEAR(r.result.specific_energy_to_peak,
              r.result.energy_absorbed_to_peak / (area * *c.specimen.length), 1e-9 * work);
  SynthConfig elastic = c;
  elastic.material.law = MaterialLaw::kElastic;
  const RoundTrip e = VirtualRoundTrip(elastic);
  EXPECT_LT(std::abs(e.result.energy_absorbed), 0.02 * e.result.energy_incident)
      << e.result.energy_absorbed;
}

// A transmitted bar of another material and diameter than the incident one (aluminium 7075,
// 20 mm, against 25 mm maraging steel), as labs use for weak rock: the virtual bar solves the
// specimen between the two impedances, the reduction reads each face on its own bar. Without
// noise and dispersion the 1-, 2- and 3-wave stresses and rates agree (the faces are in
// equilibrium, so the F1 = F2 forms are exact) and match the truth; with both, the round trip's
// tolerances hold and the energy stays the specimen's work. Read as if both bars were steel, the
// 1-wave stress is (E A)_steel / (E A)_Al = 4.4 times too high.
SynthConfig AluminiumTransmittedBar() {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  c.bars.transmitted = BarOverride{71.7e9, 2810.0, 0.020, 0.33, std::nullopt};
  c.material.youngs_modulus = 30e9;
  c.material.peak_stress = 80e6;
  return c;
}

TEST(Reduce, TransmittedBarOfItsOwnMaterialAndDiameter) {
  SynthConfig c = AluminiumTransmittedBar();
  c.recorder.noise = 0.0;
  c.recorder.dispersion = false;
  const RoundTrip r = VirtualRoundTrip(c);
  ASSERT_TRUE(r.config.bars.transmitted.has_value())
      << "the reduce config synth writes names the transmitted bar";
  EXPECT_NEAR(r.config.bars.Transmitted().WaveSpeed(), std::sqrt(71.7e9 / 2810.0), 1e-9);
  const auto peak = [](const std::vector<double>& v) {
    return *std::max_element(v.begin(), v.end());
  };
  const double p1 = peak(r.result.stress_1wave);
  EXPECT_LT(Rel(p1, peak(r.truth.stress)), 1e-3) << p1;
  EXPECT_LT(Rel(peak(r.result.stress_2wave), p1), 0.005);
  EXPECT_LT(Rel(peak(r.result.stress_3wave), p1), 0.005);
  const auto ip = static_cast<std::size_t>(
      std::max_element(r.result.stress.begin(), r.result.stress.end()) - r.result.stress.begin());
  EXPECT_LT(Rel(r.result.strain_rate_2wave[ip], r.result.strain_rate_1wave[ip]), 0.01);
  EXPECT_LT(Rel(r.result.strain_rate_3wave[ip], r.result.strain_rate_1wave[ip]), 0.01);
  EXPECT_LT(Rel(r.result.strain_at_peak, r.true_scalars["strain_at_peak"]), 0.01);
  const double work = TruthWorkUpTo(r, r.result.time_of_peak);
  EXPECT_LT(Rel(r.result.energy_absorbed_to_peak, work), 0.005)
      << r.result.energy_absorbed_to_peak << " J against " << work;
  ShpbConfig steel = r.config;
  steel.bars.transmitted.reset();
  const ReduceResult wrong = Reduce(steel, r.record);
  EXPECT_NEAR(peak(wrong.stress_1wave) / p1, 200e9 * 0.025 * 0.025 / (71.7e9 * 0.020 * 0.020),
              0.05);
}

TEST(ReduceRoundTrip, TransmittedBarOfItsOwnMaterialWithDispersionAndNoise) {
  const RoundTrip r = VirtualRoundTrip(AluminiumTransmittedBar());
  ExpectRoundTrip(r);
  const double work = TruthWorkUpTo(r, r.result.time_of_peak);
  EXPECT_LT(Rel(r.result.energy_absorbed_to_peak, work), 0.03)
      << r.result.energy_absorbed_to_peak << " J against " << work;
}

// [bars.transmitted] keys each replace the incident bar's; a new material without its own wave
// speed takes sqrt(E / rho), not the incident bar's measured speed.
TEST(ShpbBars, TransmittedBarInheritsWhatItDoesNotSet) {
  BarOptions b;
  b.youngs_modulus = 200e9;
  b.density = 8000;
  b.diameter = 0.025;
  b.poisson_ratio = 0.29;
  b.wave_speed = 4900.0;
  EXPECT_EQ(b.Transmitted().WaveSpeed(), 4900.0);
  b.transmitted = BarOverride{};
  b.transmitted->diameter = 0.02;
  EXPECT_EQ(b.Transmitted().WaveSpeed(), 4900.0);
  EXPECT_EQ(b.Transmitted().diameter, 0.02);
  EXPECT_EQ(b.Incident().diameter, 0.025);
  b.transmitted->youngs_modulus = 70e9;
  EXPECT_NEAR(b.Transmitted().WaveSpeed(), std::sqrt(70e9 / 8000.0), 1e-9);
  EXPECT_EQ(b.Transmitted().poisson_ratio, 0.29);
  b.transmitted->wave_speed = 5000.0;
  EXPECT_EQ(b.Transmitted().WaveSpeed(), 5000.0);
}

TEST(LongestPlateau, FindsTheLongestBandLimitedRun) {
  const std::vector<double> rate = {0, 10, 95, 100, 96, 99, 50, 97, 98};
  const auto [a, b] = LongestPlateau(rate, rate.size() - 1, 0.9);
  EXPECT_EQ(a, 2u);
  EXPECT_EQ(b, 6u);
}

// Tyas & Pope's amplitude correction on a rock lab's bars (50 mm, a 10 us rise, 40 mm
// cylinder): the virtual gauges read the first mode's surface strain (recorder.mode_shape), and
// the reduction with analysis.amplitude_correction reads that record as the one without the
// mode shape reads without it (the two differ by their shared dispersion and noise errors only:
// within 0.15 %), while without it the surface strain's record reads its peak more than 0.4 %
// lower (0.67 % measured). summary's dispersion_peak_change is what the corrections moved the
// peak against waves moved at c0.
SynthConfig RockLabBars() {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  c.bars.diameter = 0.05;
  c.specimen.diameter = 0.04;
  c.specimen.length = 0.04;
  c.striker.rise_time = 10e-6;
  return c;
}

TEST(ReduceRoundTrip, AmplitudeCorrectionUndoesTheModeShape) {
  const SynthConfig plain = RockLabBars();
  SynthConfig shaped = plain;
  shaped.recorder.mode_shape = true;
  const RoundTrip reference = VirtualRoundTrip(plain);
  const RoundTrip corrected = VirtualRoundTrip(shaped);
  ASSERT_TRUE(corrected.config.analysis.amplitude_correction)
      << "synth asks for it when its gauges read the mode shape";
  const RoundTrip uncorrected =
      VirtualRoundTrip(shaped, [](ShpbConfig& c) { c.analysis.amplitude_correction = false; });
  EXPECT_LT(Rel(corrected.result.peak_stress, reference.result.peak_stress), 0.0015)
      << corrected.result.peak_stress << " against " << reference.result.peak_stress;
  EXPECT_LT(uncorrected.result.peak_stress, 0.996 * reference.result.peak_stress)
      << uncorrected.result.peak_stress;
  EXPECT_LT(Rel(corrected.result.peak_stress, corrected.true_scalars["peak_stress_Pa"]), 0.01);
  const RoundTrip none = VirtualRoundTrip(shaped, [](ShpbConfig& c) {
    c.analysis.amplitude_correction = false;
    c.analysis.dispersion_correction = false;
  });
  EXPECT_GT(corrected.result.dispersion_peak_change, 0.0);
  EXPECT_NEAR(corrected.result.dispersion_peak_change,
              corrected.result.peak_stress / none.result.peak_stress - 1, 0.005);
  EXPECT_EQ(none.result.dispersion_peak_change, 0.0);
}

TEST(ReduceBadInput, AmplitudeCorrectionNeedsThePhaseCorrection) {
  testing::TempDir dir;
  std::ofstream(dir / "c.toml")
      << "[bars]\nyoungs_modulus = 2e11\ndensity = 7850\ndiameter = "
         "0.025\n[gauges]\nincident_distance = 1\n"
         "transmitted_distance = 1\n[specimen]\ndiameter = 0.01\nlength = 0.01\n[signals]\nfile = "
         "\"s.csv\"\n"
         "[analysis]\ndispersion_correction = false\namplitude_correction = true\n";
  const std::string m = ErrorText([&] { core::LoadConfig<ShpbConfig>(dir / "c.toml"); });
  EXPECT_NE(m.find("amplitude_correction without"), std::string::npos) << m;
}

}  // namespace
}  // namespace rocklab::shpb
