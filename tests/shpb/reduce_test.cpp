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
#include "tests/support/temp_dir.hpp"

namespace rocklab::shpb {
namespace {

// A steel bar set-up like the thesis' (25 mm maraging steel bars), gauges 1.5 m and 0.5 m from
// the specimen, a 0.3 m striker at 12 m/s.
SynthConfig Base(SpecimenKind kind) {
  SynthConfig c;
  c.seed = 11;
  c.bars.youngs_modulus = 200e9;
  c.bars.density = 7850;
  c.bars.diameter = 0.025;
  c.bars.poisson_ratio = 0.29;
  c.gauges.incident_distance = 1.5;
  c.gauges.transmitted_distance = 0.5;
  c.specimen.kind = kind;
  c.specimen.diameter = kind == SpecimenKind::kDisc ? 0.04 : 0.02;
  if (kind == SpecimenKind::kDisc) {
    c.specimen.thickness = 0.016;
  } else {
    c.specimen.length = 0.02;
  }
  c.striker = {0.3, 12.0, 25e-6};
  c.material.law = MaterialLaw::kElasticDamage;
  c.material.youngs_modulus = kind == SpecimenKind::kDisc ? 8e9 : 60e9;
  c.material.peak_stress = kind == SpecimenKind::kDisc ? 20e6 : 200e6;
  c.recorder.sample_rate = 10e6;
  c.recorder.pre_trigger = 100e-6;
  c.recorder.duration = 1.2e-3;
  // The same signal-to-noise ratio on the transmitted bar for both: the disc transmits about a
  // third of the cylinder's force (20 kN against 63 kN), so its gauge noise is a third.
  c.recorder.noise = kind == SpecimenKind::kDisc ? 0.6e-6 : 2e-6;
  c.recorder.dispersion = true;
  return c;
}

struct RoundTrip {
  VirtualTest truth;
  nlohmann::json true_scalars;
  ShpbConfig config;
  BarRecord record;
  ReduceResult result;
};

// Runs the virtual test, lets `alter` add a lab's artefacts to what it recorded, writes it as
// `rocklab synth shpb` does, and reduces what was written with the config `edit` changes.
RoundTrip VirtualRoundTrip(const SynthConfig& synth,
                           const std::function<void(ShpbConfig&)>& edit = {},
                           const std::function<void(VirtualTest&)>& alter = {}) {
  testing::TempDir dir;
  RoundTrip run;
  run.truth = RunVirtualTest(synth);
  if (alter) alter(run.truth);
  run.true_scalars = TruthSummary(run.truth, synth);
  {
    auto out = core::OutputFolder::Begin(dir / "v", false);
    core::WriteCsv(out.File("signals.csv"), SignalColumns(run.truth));
    std::ofstream(out.File("shpb.toml")) << ReduceConfigToml(synth, "signals.csv");
    out.Commit();
  }
  run.config = core::LoadConfig<ShpbConfig>(dir / "v" / "shpb.toml");
  if (edit) edit(run.config);
  run.record = LoadRecord(run.config);
  run.result = Reduce(run.config, run.record);
  return run;
}

double Rel(double a, double b) { return std::abs(a / b - 1.0); }

// The work of the face forces on the virtual specimen, A_s l integral sigma d eps from its truth,
// up to time t (linear in the last part interval): what the specimen took up to then.
double TruthWorkUpTo(const RoundTrip& r, double t) {
  const VirtualTest& v = r.truth;
  double work = 0.0;
  for (std::size_t k = 1; k < v.face_time.size() && v.face_time[k - 1] < t; ++k) {
    const double f =
        std::min(1.0, (t - v.face_time[k - 1]) / (v.face_time[k] - v.face_time[k - 1]));
    const double stress = v.stress[k - 1] + f * (v.stress[k] - v.stress[k - 1]);
    work += 0.5 * (v.stress[k - 1] + stress) * f * (v.strain[k] - v.strain[k - 1]);
  }
  return work * r.config.specimen.Volume();
}

void ExpectRoundTrip(const RoundTrip& r) {
  const auto& t = r.true_scalars;
  EXPECT_LT(Rel(r.result.peak_stress, t["peak_stress_Pa"]), 0.01)
      << r.result.peak_stress << " vs " << t["peak_stress_Pa"];
  EXPECT_LT(Rel(r.result.plateau.mean, t["strain_rate_plateau_per_s"]), 0.02)
      << r.result.plateau.mean << " vs " << t["strain_rate_plateau_per_s"];
  EXPECT_LT(Rel(r.result.strain_at_peak, t["strain_at_peak"]), 0.03)
      << r.result.strain_at_peak << " vs " << t["strain_at_peak"];
}

// The round trips: peak within 1 %, plateau strain rate within 2 %, strain at peak
// within 3 %, for cylinder and disc, strain and volt inputs, with dispersion and noise.
TEST(ReduceRoundTrip, CylinderStrainInput) {
  ExpectRoundTrip(VirtualRoundTrip(Base(SpecimenKind::kCylinder)));
}

TEST(ReduceRoundTrip, CylinderVoltsQuarterBridge12BitCompressionNegative) {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  c.signals.units = "volt";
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
  c.signals.units = "volt";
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

std::string ErrorText(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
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
  micro.signals.units = "microstrain";
  const double peak = VirtualRoundTrip(strain).result.peak_stress;
  EXPECT_NEAR(VirtualRoundTrip(micro).result.peak_stress, peak, 1e-9 * peak);
  SynthConfig volt = strain;
  volt.signals.units = "volt";
  volt.signals.bridge = Bridge::kHalf;
  volt.signals.excitation_voltage = 10.0;
  volt.signals.amplifier_gain = 100.0;
  SynthConfig milli = volt;
  milli.signals.units = "millivolt";
  const double v = VirtualRoundTrip(volt).result.peak_stress;
  EXPECT_NEAR(VirtualRoundTrip(milli).result.peak_stress, v, 1e-9 * v);
}

// Issue 18/20: a microstrain record read as strain gave a peak of 1.1e9 MPa with exit 0; bar
// strains no elastic bar carries are refused, naming signals.units.
TEST(ReduceBadInput, MicrostrainReadAsStrainIsRefused) {
  SynthConfig c = Base(SpecimenKind::kCylinder);
  c.signals.units = "microstrain";
  try {
    VirtualRoundTrip(c, [](ShpbConfig& cfg) { cfg.signals.units = "strain"; });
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
  c.signals.units = "volt";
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

}  // namespace
}  // namespace rocklab::shpb
namespace rocklab::shpb {
namespace {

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
