#include "shpb/scope.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/output_folder.hpp"
#include "shpb/record.hpp"
#include "shpb/reduce.hpp"
#include "shpb/report.hpp"
#include "shpb/virtual_bar.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::shpb {
namespace {

std::string ErrorText(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// A gauge-like trace: a raised-cosine pulse of 0.6 V on a 2 mV offset, 4,000 samples at 10 MHz
// from 100 us before the trigger, on a +-1 V range.
ScopeTrace Pulse(const std::string& name, double amplitude = 0.6) {
  ScopeTrace t;
  t.name = name;
  t.t0 = -100e-6;
  t.dt = 1e-7;
  t.low = -1.0;
  t.high = 1.0;
  t.volts.resize(4000);
  for (std::size_t i = 0; i < t.volts.size(); ++i) {
    const double s = static_cast<double>(i) / 4000.0;
    t.volts[i] = 0.002 + (s > 0.25 && s < 0.75
                              ? amplitude * 0.5 * (1 - std::cos(2 * M_PI * (s - 0.25) / 0.5))
                              : 0.0);
  }
  return t;
}

// The written trace read back: the same name, time base and values to half a code (plus the
// float32 rounding of LeCroy's gain and interval), and the range the header tells.
void ExpectSameTrace(const ScopeTrace& got, const ScopeTrace& want, double lsb,
                     double dt_tolerance) {
  EXPECT_EQ(got.name, want.name);
  EXPECT_NEAR(got.t0, want.t0, 1e-12);
  EXPECT_NEAR(got.dt, want.dt, dt_tolerance * want.dt);
  ASSERT_EQ(got.volts.size(), want.volts.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < got.volts.size(); ++i)
    worst = std::max(worst, std::abs(got.volts[i] - want.volts[i]));
  EXPECT_LE(worst, 0.5 * lsb * 1.001 + 1e-6) << "lsb " << lsb;
  ASSERT_TRUE(got.low && got.high);
  EXPECT_NEAR(*got.low, *want.low, 1e-5);
  EXPECT_NEAR(*got.high, *want.high, 1e-5);
}

TEST(Scope, TektronixIsfBothByteWidthsAndKeyForms) {
  testing::TempDir dir;
  const ScopeTrace t = Pulse("CH1");
  WriteTektronixIsf(dir / "a.isf", t, 2);
  WriteTektronixIsf(dir / "b.isf", t, 1);
  EXPECT_EQ(SniffScopeFormat(dir / "a.isf"), ScopeFormat::kTektronixIsf);
  ExpectSameTrace(ReadTektronixIsf(dir / "a.isf").front(), t, 2.0 / (32512 + 32768), 1e-9);
  ExpectSameTrace(ReadTektronixIsf(dir / "b.isf").front(), t, 2.0 / 255, 1e-9);
}

TEST(Scope, LecroyTrcWithItsLengthPrefix) {
  testing::TempDir dir;
  const ScopeTrace t = Pulse("C2");
  WriteLecroyTrc(dir / "C2.trc", t);
  EXPECT_EQ(SniffScopeFormat(dir / "C2.trc"), ScopeFormat::kLecroyTrc);
  ExpectSameTrace(ReadLecroyTrc(dir / "C2.trc").front(), t, 2.0 / 65535, 1e-7);
}

TEST(Scope, TektronixCsvTable) {
  testing::TempDir dir;
  const std::vector<ScopeTrace> traces = {Pulse("CH1"), Pulse("CH3", -0.4)};
  WriteTektronixCsv(dir / "tek.csv", traces);
  EXPECT_EQ(SniffScopeFormat(dir / "tek.csv"), ScopeFormat::kTektronixCsv);
  const std::vector<ScopeTrace> got = ReadTektronixCsv(dir / "tek.csv");
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].name, "CH3");
  EXPECT_NEAR(got[1].volts[2000], traces[1].volts[2000], 1e-6);
  EXPECT_NEAR(got[0].dt, 1e-7, 1e-16);
}

// The TDS layout (TDS1000/2000 "CH1.CSV"): label, value and unit beside the first rows.
TEST(Scope, TektronixCsvTdsLayout) {
  testing::TempDir dir;
  std::ofstream(dir / "F0000CH2.CSV") << "Record Length,4,Points,-0.000002,0.08,\n"
                                         "Sample Interval,1e-06,s,-0.000001,0.12,\n"
                                         "Trigger Point,2,Samples,0.000000,0.24,\n"
                                         "Source,CH2,,0.000001,-0.04,\n"
                                         "Vertical Units,V,,0.000002,0.00,\n";
  EXPECT_EQ(SniffScopeFormat(dir / "F0000CH2.CSV"), ScopeFormat::kTektronixCsv);
  const std::vector<ScopeTrace> got = ReadTektronixCsv(dir / "F0000CH2.CSV");
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].name, "CH2");
  EXPECT_NEAR(got[0].t0, -2e-6, 1e-15);
  EXPECT_NEAR(got[0].dt, 1e-6, 1e-15);
  EXPECT_EQ(got[0].volts, (std::vector<double>{0.08, 0.12, 0.24, -0.04, 0.0}));
}

// PicoScope marks a sample past its range with an infinity: it reads as the range's edge (the
// channel's extreme finite value), and that edge as the recorder's range.
TEST(Scope, PicoscopeCsvUnitsAndOverRange) {
  testing::TempDir dir;
  ScopeTrace a = Pulse("A"), b = Pulse("B", 0.9);
  b.high = 0.7;  // the pulse runs past it: written as ∞
  WritePicoscopeCsv(dir / "pico.csv", {a, b});
  EXPECT_EQ(SniffScopeFormat(dir / "pico.csv"), ScopeFormat::kPicoscopeCsv);
  const std::vector<ScopeTrace> got = ReadPicoscopeCsv(dir / "pico.csv");
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].name, "Channel A");
  EXPECT_NEAR(got[0].t0, -100e-6, 1e-12);
  EXPECT_NEAR(got[0].dt, 1e-7, 1e-13);
  EXPECT_NEAR(got[0].volts[2000], a.volts[2000], 1e-6);
  EXPECT_FALSE(got[0].high.has_value());
  ASSERT_TRUE(got[1].high.has_value());
  EXPECT_LT(*got[1].high, 0.7);
  EXPECT_GT(*got[1].high, 0.69);
  EXPECT_EQ(*std::max_element(got[1].volts.begin(), got[1].volts.end()), *got[1].high);
}

// A locale with decimal commas writes semicolons between the cells, and the µ of microseconds.
TEST(Scope, PicoscopeCsvSemicolonsAndDecimalCommas) {
  testing::TempDir dir;
  std::ofstream(dir / "p.csv")
      << "Time;Channel A\n(\xC2\xB5s);(V)\n\n-1,0;0,5\n0,0;-\xE2\x88\x9E\n1,0;0,25\n";
  const std::vector<ScopeTrace> got = ReadPicoscopeCsv(dir / "p.csv");
  ASSERT_EQ(got.size(), 1u);
  EXPECT_NEAR(got[0].t0, -1e-6, 1e-15);
  EXPECT_NEAR(got[0].dt, 1e-6, 1e-15);
  EXPECT_EQ(got[0].volts, (std::vector<double>{0.5, 0.25, 0.25}));
  ASSERT_TRUE(got[0].low.has_value());
  EXPECT_EQ(*got[0].low, 0.25);
}

TEST(ScopeBadInput, TruncatedUnknownAndWrongUnits) {
  testing::TempDir dir;
  const ScopeTrace t = Pulse("CH1");
  WriteTektronixIsf(dir / "a.isf", t, 2);
  std::filesystem::resize_file(dir / "a.isf", std::filesystem::file_size(dir / "a.isf") - 100);
  EXPECT_NE(ErrorText([&] { ReadTektronixIsf(dir / "a.isf"); }).find("announces 8000 bytes"),
            std::string::npos);
  WriteLecroyTrc(dir / "c.trc", t);
  std::filesystem::resize_file(dir / "c.trc", 300);
  EXPECT_NE(ErrorText([&] { ReadLecroyTrc(dir / "c.trc"); }).find("no WAVEDESC"),
            std::string::npos);
  std::ofstream(dir / "x.trc") << "not a trace";
  EXPECT_NE(ErrorText([&] { ReadLecroyTrc(dir / "x.trc"); }).find("no WAVEDESC"),
            std::string::npos);
  std::ofstream(dir / "p.csv") << "Time,Channel A\n(ms),(A)\n\n0,1\n1,2\n";
  EXPECT_NE(ErrorText([&] { ReadPicoscopeCsv(dir / "p.csv"); }).find("unit '(A)'"),
            std::string::npos);
  std::ofstream(dir / "q.isf") << ":WFMPRE:BYT_NR 1;XUNIT \"Hz\";YUNIT \"V\";:CURVE #14abcd";
  EXPECT_NE(ErrorText([&] { ReadTektronixIsf(dir / "q.isf"); }).find("XUNIT \"Hz\""),
            std::string::npos);
}

// The virtual bar's record (half-bridge volts, dispersion and noise) exported as a LeCroy scope
// saves it, one .trc a channel, reduces as its CSV does: the 16-bit codes over +-1 V move the
// peak by less than 0.1 %. The same record as a PicoScope CSV with the transmitted channel past
// a 0.25 V range is refused, naming the channel and the range from the file.
SynthConfig VoltRecord() {
  SynthConfig c;
  c.seed = 3;
  c.bars.youngs_modulus = 200e9;
  c.bars.density = 7850;
  c.bars.diameter = 0.025;
  c.gauges.incident_distance = 1.5;
  c.gauges.transmitted_distance = 0.5;
  c.specimen.kind = SpecimenKind::kCylinder;
  c.specimen.diameter = 0.02;
  c.specimen.length = 0.02;
  c.striker = {0.3, 12.0, 25e-6};
  c.material.law = MaterialLaw::kElasticDamage;
  c.material.youngs_modulus = 60e9;
  c.material.peak_stress = 200e6;
  c.recorder.sample_rate = 10e6;
  c.recorder.pre_trigger = 100e-6;
  c.recorder.duration = 1.2e-3;
  c.recorder.noise = 2e-6;
  c.recorder.dispersion = true;
  c.signals.units = SignalUnit::kVolt;
  c.signals.bridge = Bridge::kHalf;
  c.signals.excitation_voltage = 5.0;
  c.signals.amplifier_gain = 100.0;
  return c;
}

ShpbConfig ReduceConfig(const SynthConfig& synth, const testing::TempDir& dir,
                        const std::string& extra) {
  std::ofstream(dir / "shpb.toml") << ReduceConfigToml(synth, "unused.csv") << extra;
  ShpbConfig c = core::LoadConfig<ShpbConfig>(dir / "shpb.toml");
  return c;
}

TEST(ScopeRecord, LecroyFilesReduceAsTheirCsvDoes) {
  testing::TempDir dir;
  const SynthConfig synth = VoltRecord();
  const VirtualTest v = RunVirtualTest(synth);
  const double dt = 1.0 / synth.recorder.sample_rate;
  ShpbConfig csv = ReduceConfig(synth, dir, "");
  ScopeTrace inc{"C1", v.time.front(), dt, v.incident, -1.0, 1.0},
      tr{"C2", v.time.front(), dt, v.transmitted, -1.0, 1.0};
  WriteLecroyTrc(dir / "C1--shot--00001.trc", inc);
  WriteLecroyTrc(dir / "C2--shot--00001.trc", tr);
  std::ofstream(dir / "signals.csv") << "time_s,incident,transmitted\n";
  {
    std::ofstream out(dir / "signals.csv", std::ios::app);
    out.precision(17);
    for (std::size_t i = 0; i < v.time.size(); ++i)
      out << v.time[i] << "," << v.incident[i] << "," << v.transmitted[i] << "\n";
  }
  ShpbConfig from_csv = csv;
  from_csv.signals.file = dir / "signals.csv";
  const ReduceResult a = Reduce(from_csv, LoadRecord(from_csv));
  ShpbConfig from_trc = csv;
  from_trc.signals.file.clear();
  from_trc.signals.incident_file = dir / "C1--shot--00001.trc";
  from_trc.signals.transmitted_file = dir / "C2--shot--00001.trc";
  const ReduceResult b = Reduce(from_trc, LoadRecord(from_trc));
  EXPECT_LT(std::abs(b.peak_stress / a.peak_stress - 1), 1e-3)
      << b.peak_stress << " against " << a.peak_stress;
  EXPECT_LT(std::abs(b.strain_rate_mean_loading / a.strain_rate_mean_loading - 1), 2e-3);
  EXPECT_EQ(from_trc.Inputs().size(), 2u);
}

TEST(ScopeRecord, APicoscopeChannelPastItsRangeIsRefusedNamingIt) {
  testing::TempDir dir;
  const SynthConfig synth = VoltRecord();
  const VirtualTest v = RunVirtualTest(synth);
  const double dt = 1.0 / synth.recorder.sample_rate;
  const double top = *std::max_element(v.transmitted.begin(), v.transmitted.end());
  ScopeTrace inc{"A", v.time.front(), dt, v.incident, -1.0, 1.0},
      tr{"B", v.time.front(), dt, v.transmitted, -1.0, 0.6 * top};
  WritePicoscopeCsv(dir / "shot.csv", {inc, tr});
  ShpbConfig c = ReduceConfig(synth, dir, "");
  c.signals.file = dir / "shot.csv";
  c.signals.incident_column = "Channel A";
  c.signals.transmitted_column = "Channel B";
  const std::string m = ErrorText([&] { Reduce(c, LoadRecord(c)); });
  EXPECT_NE(m.find("transmitted signal clipped"), std::string::npos) << m;
  EXPECT_NE(m.find("range"), std::string::npos) << m;
  c.signals.transmitted_column = "Channel C";
  const std::string missing = ErrorText([&] { LoadRecord(c); });
  EXPECT_NE(missing.find("no channel 'Channel C'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("'Channel B'"), std::string::npos) << missing;
  c.signals.transmitted_column = "Channel B";
  c.signals.units = SignalUnit::kStrain;
  EXPECT_NE(ErrorText([&] { LoadRecord(c); }).find("units = \"volt\""), std::string::npos);
}

// Channels of one shot in files of their own must share the acquisition's time base.
TEST(ScopeRecord, ChannelsOnDifferentTimeBasesAreRefused) {
  testing::TempDir dir;
  ScopeTrace a = Pulse("C1"), b = Pulse("C2");
  b.dt = 2e-7;
  WriteLecroyTrc(dir / "C1.trc", a);
  WriteLecroyTrc(dir / "C2.trc", b);
  ShpbConfig c = ReduceConfig(VoltRecord(), dir, "");
  c.signals.file.clear();
  c.signals.incident_file = dir / "C1.trc";
  c.signals.transmitted_file = dir / "C2.trc";
  const std::string m = ErrorText([&] { LoadRecord(c); });
  EXPECT_NE(m.find("one acquisition"), std::string::npos) << m;
}

}  // namespace
}  // namespace rocklab::shpb

namespace rocklab::shpb {
namespace {

// `rocklab synth shpb` with recorder.format: the virtual record written as each scope exports
// it (one file a channel for .isf and .trc, one table for the .csv formats), with the shpb.toml
// that reads it; each reduces to the CSV route's peak within 0.1 % (the 16-bit codes over twice
// the swing), and a two-gauge record keeps its gauges apart.
TEST(ScopeRecord, SynthWritesEachScopeFormat) {
  SynthConfig base = VoltRecord();
  double csv_peak = 0.0;
  for (const SignalFormat f :
       {SignalFormat::kCsv, SignalFormat::kTektronixIsf, SignalFormat::kTektronixCsv,
        SignalFormat::kLecroyTrc, SignalFormat::kPicoscopeCsv}) {
    testing::TempDir dir;
    SynthConfig c = base;
    c.recorder.format = f;
    const VirtualTest v = RunVirtualTest(c);
    {
      auto out = core::OutputFolder::Begin(dir / "v", false);
      WriteVirtualTest(out, c, v);
      out.Commit();
    }
    const ShpbConfig config = core::LoadConfig<ShpbConfig>(dir / "v" / "shpb.toml");
    const ReduceResult r = Reduce(config, LoadRecord(config));
    if (f == SignalFormat::kCsv) {
      csv_peak = r.peak_stress;
      continue;
    }
    EXPECT_LT(std::abs(r.peak_stress / csv_peak - 1), 1e-3)
        << core::EnumToString(f) << ": " << r.peak_stress << " against " << csv_peak;
  }
  SynthConfig two = base;
  two.recorder.format = SignalFormat::kLecroyTrc;
  for (const auto& [bar, column] :
       {std::pair{BarSide::kIncident, "a"}, std::pair{BarSide::kIncident, "b"},
        std::pair{BarSide::kTransmitted, "c"}, std::pair{BarSide::kTransmitted, "d"}}) {
    VirtualGaugeOptions g;
    g.bar = bar;
    g.column = column;
    two.recorder.gauge.push_back(g);
  }
  testing::TempDir dir;
  {
    auto out = core::OutputFolder::Begin(dir / "v", false);
    WriteVirtualTest(out, two, RunVirtualTest(two));
    out.Commit();
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "v" / "C4.trc"));
  const ShpbConfig config = core::LoadConfig<ShpbConfig>(dir / "v" / "shpb.toml");
  const ReduceResult r = Reduce(config, LoadRecord(config));
  EXPECT_EQ(r.gauges.size(), 4u);
  EXPECT_LT(std::abs(r.peak_stress / csv_peak - 1), 0.01);
}

}  // namespace
}  // namespace rocklab::shpb
