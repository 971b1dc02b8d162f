#include "shpb/reduce.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "shpb/dispersion.hpp"
#include "shpb/report.hpp"
#include "shpb/virtual_bar.hpp"
#include "tests/shpb/reduce_support.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::shpb {
namespace {

using namespace reduce_test;  // NOLINT: the shared fixtures of the reduction tests

// within 3 %, for cylinder and disc, strain and volt inputs, with dispersion and noise.
TEST(ReduceRoundTrip, CylinderStrainInput) {
  ExpectRoundTrip(VirtualRoundTrip(Base(SpecimenKind::kCylinder)));
}

TEST(ReduceRoundTrip, CylinderVoltsQuarterBridge12BitCompressionNegative) {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  c.signals.units = SignalUnit::kVolt;
  c.signals.bridge = Bridge::kQuarter;
  c.signals.gauge_factor = 2.1;
  c.signals.excitation_voltage = 10.0;
  c.signals.amplifier_gain = 100.0;
  c.signals.compression_positive = false;
  c.recorder.bits = 12;
  c.recorder.range = 2.5;  // V; the incident plateau is about 0.63 V
  ExpectRoundTrip(VirtualRoundTrip(c));
}

TEST(ReduceRoundTrip, DiscStrainInput) {
  ExpectRoundTrip(VirtualRoundTrip(Base(SpecimenKind::kDisc)));
}

TEST(ReduceRoundTrip, DiscVoltsHalfBridge) {
  SynthConfig c = Base(SpecimenKind::kDisc);
  c.signals.units = SignalUnit::kVolt;
  c.signals.bridge = Bridge::kHalf;
  c.signals.gauge_factor = 2.0;
  c.signals.excitation_voltage = 5.0;
  c.signals.amplifier_gain = 500.0;
  ExpectRoundTrip(VirtualRoundTrip(c));
}

// An elastic specimen's stress against strain has its modulus as slope (least squares over
// 20-80 % of the peak, loading branch).
TEST(Reduce, ElasticSpecimenReducesToItsModulus) {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  c.material.law = MaterialLaw::kElastic;
  c.material.youngs_modulus = 40e9;
  c.recorder.noise = 0.0;
  const RoundTrip r = VirtualRoundTrip(c);
  const auto& s = r.result.stress;
  const auto& e = r.result.strain;
  const auto ip = static_cast<std::size_t>(std::max_element(s.begin(), s.end()) - s.begin());
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  for (std::size_t j = 0; j <= ip; ++j) {
    if (s[j] < 0.2 * s[ip] || s[j] > 0.8 * s[ip]) continue;
    sx += e[j];
    sy += s[j];
    sxx += e[j] * e[j];
    sxy += e[j] * s[j];
    n += 1;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  EXPECT_LT(Rel(slope, 40e9), 0.01) << slope;
}

// With a massless specimen the faces are in equilibrium: 1-, 2- and 3-wave stresses agree, and
// the stress matches the true face force (without dispersion the reduction is exact).
TEST(Reduce, OneTwoThreeWaveAgreeAndMatchTrueForce) {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  c.recorder.noise = 0.0;
  c.recorder.dispersion = false;
  const RoundTrip r = VirtualRoundTrip(c);
  const auto peak = [](const std::vector<double>& v) {
    return *std::max_element(v.begin(), v.end());
  };
  const double p1 = peak(r.result.stress_1wave);
  EXPECT_LT(Rel(peak(r.result.stress_2wave), p1), 0.005);
  EXPECT_LT(Rel(peak(r.result.stress_3wave), p1), 0.005);
  EXPECT_NEAR(r.result.equilibrium_ratio_at_peak, 1.0, 0.01);
  EXPECT_LT(Rel(p1, *std::max_element(r.truth.stress.begin(), r.truth.stress.end())), 1e-3);
  // 1-, 2- and 3-wave strain rates agree too (in equilibrium eps_r = eps_t - eps_i makes the
  // 2-wave rate 2 c0 (eps_i - eps_t) / l the 1-wave one), and the configured one is the one asked.
  const auto ip = static_cast<std::size_t>(
      std::max_element(r.result.stress.begin(), r.result.stress.end()) - r.result.stress.begin());
  EXPECT_LT(Rel(r.result.strain_rate_3wave[ip], r.result.strain_rate_1wave[ip]), 0.01);
  EXPECT_LT(Rel(r.result.strain_rate_2wave[ip], r.result.strain_rate_1wave[ip]), 0.01);
  EXPECT_EQ(r.result.strain_rate, r.result.strain_rate_1wave);
  for (const WaveAnalysis w : {WaveAnalysis::kTwoWave, WaveAnalysis::kThreeWave}) {
    ShpbConfig config = r.config;
    config.analysis.strain_rate = w;
    const ReduceResult again = Reduce(config, r.record);
    EXPECT_EQ(again.strain_rate,
              w == WaveAnalysis::kTwoWave ? again.strain_rate_2wave : again.strain_rate_3wave);
  }
}

// The crack-damage stress is the stress at the crack time: put the crack where the truth is at
// 80 % of its peak on the loading branch.
TEST(Reduce, CrackDamageStressIsStressAtCrackTime) {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  const VirtualTest truth = RunVirtualTest(c);
  const auto ip = static_cast<std::size_t>(
      std::max_element(truth.stress.begin(), truth.stress.end()) - truth.stress.begin());
  std::size_t k = ip;
  while (k > 0 && truth.stress[k] > 0.8 * truth.stress[ip]) --k;
  const double crack = truth.face_time[k];
  const RoundTrip r =
      VirtualRoundTrip(c, [&](ShpbConfig& cfg) { cfg.crack = CrackOptions{crack}; });
  ASSERT_TRUE(r.result.crack_damage_ratio.has_value());
  EXPECT_NEAR(*r.result.crack_damage_ratio, 0.8, 0.02);
  EXPECT_NEAR(*r.result.crack_damage_stress / truth.stress[k], 1.0, 0.02);
}

TEST(ReduceBadInput, CrackTimeOutsideTheWindow) {
  const std::string m = ErrorText([] {
    VirtualRoundTrip(Base(SpecimenKind::kCylinder),
                     [](ShpbConfig& cfg) { cfg.crack = CrackOptions{5e-3}; });
  });
  EXPECT_NE(m.find("crack.time"), std::string::npos) << m;
}

TEST(ReduceBadInput, MissingColumn) {
  const std::string m = ErrorText([] {
    VirtualRoundTrip(Base(SpecimenKind::kCylinder),
                     [](ShpbConfig& cfg) { cfg.signals.incident_column = "incidnet"; });
  });
  EXPECT_NE(m.find("no column 'incidnet'"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'incident'?"), std::string::npos) << m;
}

// Records in microstrain and millivolts (issue 20): the same strains as in strain and volts, so
// the same reduction to round-off.
TEST(ReduceRoundTrip, MicrostrainAndMillivoltRecordsReduceAsStrainAndVolts) {
  SynthConfig strain = Base(SpecimenKind::kCylinder);
  SynthConfig micro = strain;
  micro.signals.units = SignalUnit::kMicrostrain;
  const double peak = VirtualRoundTrip(strain).result.peak_stress;
  EXPECT_NEAR(VirtualRoundTrip(micro).result.peak_stress, peak, 1e-9 * peak);
  SynthConfig volt = strain;
  volt.signals.units = SignalUnit::kVolt;
  volt.signals.bridge = Bridge::kHalf;
  volt.signals.excitation_voltage = 10.0;
  volt.signals.amplifier_gain = 100.0;
  SynthConfig milli = volt;
  milli.signals.units = SignalUnit::kMillivolt;
  const double v = VirtualRoundTrip(volt).result.peak_stress;
  EXPECT_NEAR(VirtualRoundTrip(milli).result.peak_stress, v, 1e-9 * v);
}

// Issue 18/20: a microstrain record read as strain gave a peak of 1.1e9 MPa with exit 0; bar
// strains no elastic bar carries are refused, naming signals.units.
TEST(ReduceBadInput, MicrostrainReadAsStrainIsRefused) {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  c.signals.units = SignalUnit::kMicrostrain;
  try {
    VirtualRoundTrip(c, [](ShpbConfig& cfg) { cfg.signals.units = SignalUnit::kStrain; });
    FAIL() << "expected an InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.errors()[0].where.key, "signals.units");
    EXPECT_NE(std::string(e.what()).find("microstrain read as strain"), std::string::npos)
        << e.what();
  }
}

TEST(ReduceBadInput, NaNCellNamesLineAndColumn) {
  testing::TempDir dir;
  const VirtualTest v = RunVirtualTest(Base(SpecimenKind::kCylinder));
  std::vector<double> inc = v.incident;
  inc[100] = std::nan("");
  const std::vector<core::CsvOutColumn> cols = {
      {"time_s", v.time}, {"incident", inc}, {"transmitted", v.transmitted}};
  core::WriteCsv(dir / "signals.csv", cols);
  std::ofstream(dir / "shpb.toml")
      << ReduceConfigToml(Base(SpecimenKind::kCylinder), "signals.csv");
  const std::string m =
      ErrorText([&] { LoadRecord(core::LoadConfig<ShpbConfig>(dir / "shpb.toml")); });
  EXPECT_NE(m.find("signals.csv:102: column 2 'incident': 'nan': a finite number"),
            std::string::npos)
      << m;
}

TEST(ReduceBadInput, NoPulseFound) {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  c.striker.velocity = 1e-3;  // a pulse far below the noise
  const std::string m = ErrorText([&] { VirtualRoundTrip(c); });
  EXPECT_NE(m.find("no incident pulse found"), std::string::npos) << m;
}

TEST(ReduceBadInput, PulseCutByRecordEnd) {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  c.recorder.duration = 0.65e-3;  // the reflected pulse arrives at about 0.6 ms
  const std::string m = ErrorText([&] { VirtualRoundTrip(c); });
  EXPECT_NE(m.find("cut by the record end"), std::string::npos) << m;
}

TEST(ReduceBadInput, ClippedSignalAtRecorderLimit) {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  c.signals.units = SignalUnit::kVolt;
  c.signals.bridge = Bridge::kHalf;
  c.signals.gauge_factor = 2.0;
  c.signals.excitation_voltage = 10.0;
  c.signals.amplifier_gain = 100.0;
  c.recorder.bits = 8;
  c.recorder.range = 1.0;  // V; the incident plateau needs 1.19 V
  const std::string m = ErrorText([&] { VirtualRoundTrip(c); });
  EXPECT_NE(m.find("incident signal clipped"), std::string::npos) << m;
}

TEST(ReduceBadInput, ClippingDetectedWithoutAClipLevel) {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  c.recorder.range = 1.0e-3;  // strain; the plateau is 1.19e-3
  const std::string m = ErrorText(
      [&] { VirtualRoundTrip(c, [](ShpbConfig& cfg) { cfg.signals.clip_level.reset(); }); });
  EXPECT_NE(m.find("consecutive samples sit at"), std::string::npos) << m;
}

// A noise-free trapezoid record written by hand, as a user's model makes one: raised-cosine
// rise and fall of 100 samples and a flat top of 300 at 10 MS/s, the reflected and transmitted
// pulses where the steel bars of Base put them (1.5 m and 0.5 m of gauge distance), in
// equilibrium (eps_t = eps_i + eps_r). `top` caps the incident channel, as a recorder's range
// would.
BarRecord HandMadeRecord(double top, double transmitted_fraction = 0.4) {
  constexpr double kAmplitude = 1.2e-3;
  const double dt = 1e-7, c0 = std::sqrt(200e9 / 7850.0);
  const auto shape = [](std::size_t k) {
    constexpr double kPi = 3.14159265358979323846;
    if (k < 100) return 0.5 * (1 - std::cos(kPi * static_cast<double>(k) / 100.0));
    if (k < 400) return 1.0;
    if (k < 500) return 0.5 * (1 + std::cos(kPi * static_cast<double>(k - 400) / 100.0));
    return 0.0;
  };
  const std::size_t n = 9000, start = 1000;
  const auto reflected = start + static_cast<std::size_t>(std::lround(3.0 / c0 / dt));
  const auto transmitted = start + static_cast<std::size_t>(std::lround(2.0 / c0 / dt));
  std::vector<double> incident(n, 0.0), transmitted_bar(n, 0.0);
  for (std::size_t k = 0; k < 500; ++k) {
    incident[start + k] = std::min(top, kAmplitude * shape(k));
    incident[reflected + k] = -0.6 * kAmplitude * shape(k);
    transmitted_bar[transmitted + k] = transmitted_fraction * kAmplitude * shape(k);
  }
  return StrainRecord("hand-made", 0.0, dt, incident, transmitted_bar);
}

// Issue 20: a noise-free record's own flat top (reached by its smooth rise) is no clipping; the
// same record cut by a recorder's range at 70 % of its plateau still is (the cut comes while the
// pulse rises steeply). Before, both were refused as clipped.
TEST(ReduceRoundTrip, NoiseFreeFlatTopIsNotClipping) {
  ShpbConfig config = VirtualRoundTrip(Base(SpecimenKind::kCylinder)).config;
  config.signals.clip_level.reset();
  config.analysis.dispersion_correction = false;
  const ReduceResult r = Reduce(config, HandMadeRecord(1.0));
  // 1-wave stress: E eps_t A_bar / A_s at the transmitted plateau (0.4 x 1.2e-3 strain).
  const double expected = 200e9 * 0.4 * 1.2e-3 * std::pow(0.025 / 0.02, 2);
  EXPECT_LT(Rel(r.peak_stress, expected), 0.01) << r.peak_stress << " against " << expected;
  const std::string m = ErrorText([&] { Reduce(config, HandMadeRecord(0.7 * 1.2e-3)); });
  EXPECT_NE(m.find("consecutive samples sit at"), std::string::npos) << m;
}

// The rate rock labs report, the mean strain rate from where the stress rises through half its
// peak to the peak, against the same mean of the virtual test's true history.
TEST(ReduceRoundTrip, MeanLoadingStrainRateMatchesTheTruth) {
  for (const SpecimenKind kind : {SpecimenKind::kCylinder, SpecimenKind::kDisc}) {
    const RoundTrip r = VirtualRoundTrip(Base(kind));
    const std::vector<double>& stress = r.truth.stress;
    const auto ip =
        static_cast<std::size_t>(std::max_element(stress.begin(), stress.end()) - stress.begin());
    std::size_t a = ip;
    while (a > 0 && stress[a - 1] >= 0.5 * stress[ip]) --a;
    double truth = 0;
    for (std::size_t j = a; j <= ip; ++j) truth += r.truth.strain_rate[j];
    truth /= static_cast<double>(ip - a + 1);
    EXPECT_LT(Rel(r.result.strain_rate_mean_loading, truth), 0.03)
        << r.result.strain_rate_mean_loading << " against " << truth;
    EXPECT_TRUE(r.result.equilibrium_ok);
    EXPECT_TRUE(r.result.warnings.empty());
  }
}

// F1/F2 far from 1 over the loading (here the transmitted pulse half what equilibrium gives, as
// a wrong gauge factor on that bar would make it) is written with a warning, not silently.
TEST(ReduceRoundTrip, NoEquilibriumIsWarned) {
  ShpbConfig config = VirtualRoundTrip(Base(SpecimenKind::kCylinder)).config;
  config.signals.clip_level.reset();
  config.analysis.dispersion_correction = false;
  EXPECT_TRUE(Reduce(config, HandMadeRecord(1.0)).equilibrium_ok);
  const ReduceResult r = Reduce(config, HandMadeRecord(1.0, 0.2));
  EXPECT_NEAR(r.equilibrium_ratio_loading, 2.0, 0.1);  // F1 = EA (1 - 0.6) eps, F2 = EA 0.2 eps
  EXPECT_FALSE(r.equilibrium_ok);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("not in equilibrium"), std::string::npos) << r.warnings[0];
}

// Issue 20: reversed polarity and swapped channels are said as such (they read as a noise level
// 200x too high or a reflected pulse cut by the record end before).
TEST(ReduceBadInput, ReversedPolarityAndSwappedChannelsAreNamed) {
  const auto key_of = [](const std::function<void(ShpbConfig&)>& edit) {
    try {
      VirtualRoundTrip(Base(SpecimenKind::kCylinder), edit);
    } catch (const core::InputError& e) {
      return e.errors()[0].where.key + ": " + e.what();
    }
    return std::string("no error");
  };
  const std::string polarity = key_of(
      [](ShpbConfig& c) { c.signals.compression_positive = !c.signals.compression_positive; });
  EXPECT_EQ(polarity.rfind("signals.compression_positive: ", 0), 0u) << polarity;
  EXPECT_NE(polarity.find("polarity is reversed"), std::string::npos) << polarity;
  const std::string swapped = key_of(
      [](ShpbConfig& c) { std::swap(c.signals.incident_column, c.signals.transmitted_column); });
  EXPECT_EQ(swapped.rfind("signals.incident_column: ", 0), 0u) << swapped;
  EXPECT_NE(swapped.find("columns look swapped"), std::string::npos) << swapped;
}

TEST(ReduceBadInput, GaugeTooCloseForThePulse) {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  c.gauges.incident_distance = 0.2;  // 2 x 0.2 m / c0 = 80 us < the 120 us pulse
  const std::string m = ErrorText([&] { VirtualRoundTrip(c); });
  EXPECT_NE(m.find("before that"), std::string::npos) << m;
  EXPECT_NE(m.find("gauges.incident_distance of at least"), std::string::npos) << m;
}

// The mean strain rate over the loading branch of the truth (stress from half its peak to it).
}  // namespace
}  // namespace rocklab::shpb
