#include "shpb/record.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "core/error.hpp"
#include "shpb/reduce.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::shpb {
namespace {

const std::filesystem::path kShared(ROCKLAB_SHARED_DIR);

std::filesystem::path SharedFile(const std::string& relative) {
  return kShared / "data" / relative;
}

#define REQUIRE_SHARED(path) \
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "../shared/data is absent: " << (path)

// The LANL copper record (../shared/data/lanl_hoppybar_cu/README.md): 5000 samples per waveform
// from t0 = -50 us at dt = 0.1 us, and the header values quoted there.
TEST(LanlRaw, ReadsHeaderAndWaveforms) {
  const auto file = SharedFile("lanl_hoppybar_cu/20061201_1148HE_CuOFE_273K.raw");
  REQUIRE_SHARED(file);
  const LanlRaw raw = ReadLanlRaw(file);
  EXPECT_EQ(raw.incident.size(), 5000u);
  EXPECT_EQ(raw.transmitted.size(), 5000u);
  EXPECT_DOUBLE_EQ(raw.t0, -5.0e-5);
  EXPECT_DOUBLE_EQ(raw.dt, 1.0e-7);
  EXPECT_EQ(raw.properties.at("Initial Sample Diameter(mm)"), "6.34");
  EXPECT_EQ(raw.properties.at("Transmitted Bar Gain"), "200");
  std::vector<std::string> notes;
  const ShpbConfig c = ConfigFromLanlRaw(file, notes);
  EXPECT_DOUBLE_EQ(c.bars.density, 4416.0);  // g/cm^3 under a kg/m^3 label
  EXPECT_NEAR(*c.bars.wave_speed, 4974.964141, 1e-9);
  EXPECT_DOUBLE_EQ(c.gauges.incident_distance, 0.381);
  EXPECT_DOUBLE_EQ(*c.specimen.length, 3.204e-3);
  EXPECT_FALSE(c.bars.transmitted.has_value()) << "the header's two bars are the same Ti-6Al-4V";
  EXPECT_EQ(notes.size(), 3u);  // each bar's density unit, the gains
}

// End to end from the file's own metadata. Expected values are the README's independent scratch
// check (incident plateau about 1.9e-3, mean rate about 3.4e3 /s, stress rising to about
// 330 MPa by 15 % strain, front/back force ratio 0.99 over the middle of the window).
TEST(LanlRaw, CopperRecordReducesFromItsOwnMetadata) {
  const auto file = SharedFile("lanl_hoppybar_cu/20061201_1148HE_CuOFE_273K.raw");
  REQUIRE_SHARED(file);
  std::vector<std::string> notes;
  const ShpbConfig c = ConfigFromLanlRaw(file, notes);
  const ReduceResult r = Reduce(c, LoadRecord(c));
  std::vector<double> inc = r.incident;
  std::nth_element(inc.begin(), inc.begin() + static_cast<std::ptrdiff_t>(inc.size() * 3 / 5),
                   inc.end());
  EXPECT_NEAR(inc[inc.size() * 3 / 5], 1.9e-3, 0.15e-3);
  EXPECT_NEAR(r.plateau.mean, 3.4e3, 0.5e3);
  EXPECT_NEAR(r.peak_stress, 330e6, 25e6);
  EXPECT_NEAR(r.strain_at_peak, 0.15, 0.02);
  EXPECT_NEAR(r.equilibrium_ratio_plateau, 0.99, 0.05);
}

// The epoxy record (../shared/data/epoxy_shpb_sample01/README.md) from its scope CSV and the
// authors' 5.01e-4 strain/V. Independent estimates from the raw volts: incident plateau
// 1.85 V -> 9.3e-4; peak stress E (A_b/A_s) k V_t with V_t the largest 4 us running mean of the
// baseline-free transmitted volts (0.648 V, numpy on the CSV): 210e9 x 4 x 5.01e-4 x 0.648 =
// 273 MPa. The front/back balance of a 4 mm polymer specimen at its yield peak is near 1.
TEST(EpoxyRecord, ReducesFromScopeVolts) {
  const auto file = SharedFile("epoxy_shpb_sample01/scope_ch1_incident_ch3_transmitted.csv");
  REQUIRE_SHARED(file);
  testing::TempDir dir;
  std::ofstream(dir / "epoxy.toml")
      << "[bars]\nyoungs_modulus = 210e9\ndensity = 7800\ndiameter = 0.020\n"
      << "[gauges]\nincident_distance = 1.018\ntransmitted_distance = 0.741\n"
      << "[specimen]\nkind = \"cylinder\"\ndiameter = 0.010\nlength = 0.004\n"
      << "[signals]\nfile = \"" << file.string() << "\"\n"
      << "incident_column = \"incident_bar_V\"\ntransmitted_column = \"transmitted_bar_V\"\n"
      << "units = \"volt\"\nbridge = \"calibrated\"\nstrain_per_volt = 5.01e-4\n"
      << "compression_positive = false\n";
  const ShpbConfig c = core::LoadConfig<ShpbConfig>(dir / "epoxy.toml");
  const ReduceResult r = Reduce(c, LoadRecord(c));
  std::vector<double> inc = r.incident;
  std::nth_element(inc.begin(), inc.begin() + static_cast<std::ptrdiff_t>(inc.size() / 2),
                   inc.end());
  EXPECT_NEAR(inc[inc.size() / 2], 9.3e-4, 0.5e-4);
  EXPECT_NEAR(r.peak_stress, 273e6, 8e6);
  EXPECT_NEAR(r.equilibrium_ratio_at_peak, 1.0, 0.2);
  // The reflected pulse arrives 2 x 1.018 / 5188.7 = 392 us after the incident one.
  EXPECT_NEAR(r.reflected_window.start - r.incident_window.start, 392.4e-6, 0.2e-6);
}

// The five 945 steel records (../shared/data/steel945_shpb/README.md: 20 mm steel bars, gauges
// 1.020 and 0.770 m, 8 x 4 mm cylinders, microstrain with compression negative) all reduce from
// the authors' metadata, in equilibrium, and each 1-wave peak is, within 2 %, the independent
// estimate E (A_b / A_s) max eps_t with eps_t the transmitted microstrain less the mean of its
// first 2,000 samples, as a 25-sample (0.8 us) running mean (numpy on the CSVs: 1199, 1131,
// 1117, 1038, 1038 MPa; rocklab 1197, 1129, 1112, 1033, 1029).
TEST(SteelRecords, ReduceFromTheAuthorsMetadata) {
  for (const char* n : {"02", "03", "04", "05", "06"}) {
    const auto file = SharedFile(std::string("steel945_shpb/945steel_compression_") + n + ".csv");
    REQUIRE_SHARED(file);
    testing::TempDir dir;
    std::ofstream(dir / "steel.toml")
        << "[bars]\nyoungs_modulus = 210e9\ndensity = 7800\ndiameter = 0.020\n"
        << "[gauges]\nincident_distance = 1.020\ntransmitted_distance = 0.770\n"
        << "[specimen]\nkind = \"cylinder\"\ndiameter = 0.008\nlength = 0.004\n"
        << "[signals]\nfile = \"" << file.string() << "\"\n"
        << "incident_column = \"incident_microstrain\"\ntransmitted_column = "
           "\"transmitted_microstrain\"\n"
        << "units = \"microstrain\"\ncompression_positive = false\n";
    const ShpbConfig c = core::LoadConfig<ShpbConfig>(dir / "steel.toml");
    const BarRecord record = LoadRecord(c);
    const ReduceResult r = Reduce(c, record);
    std::vector<double> tr = record.transmitted;
    double base = 0.0;
    for (std::size_t i = 0; i < 2000; ++i) base += tr[i] / 2000.0;
    double top = 0.0, run = 0.0;
    for (std::size_t i = 0; i < tr.size(); ++i) {
      run += tr[i] - base;
      if (i >= 25) run -= tr[i - 25] - base;
      if (i >= 24) top = std::max(top, run / 25.0);
    }
    const double estimate = 210e9 * (20.0 / 8.0) * (20.0 / 8.0) * top;
    EXPECT_NEAR(r.peak_stress / estimate, 1.0, 0.02)
        << n << ": " << r.peak_stress << " against " << estimate;
    EXPECT_TRUE(r.equilibrium_ok) << n << ": F1/F2 " << r.equilibrium_ratio_loading;
    EXPECT_TRUE(r.warnings.empty()) << n << ": " << r.warnings.front();
  }
}

TEST(Record, NonUniformTimeColumnIsAnError) {
  testing::TempDir dir;
  std::ofstream csv(dir / "s.csv");
  csv << "time_s,incident,transmitted\n";
  for (int i = 0; i < 200; ++i) csv << (i < 100 ? i : i + 5) * 1e-7 << ",0,0\n";
  csv.close();
  ShpbConfig c;
  c.signals.file = dir / "s.csv";
  try {
    LoadRecord(c);
    FAIL() << "expected an InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("uniform"), std::string::npos) << e.what();
  }
}

TEST(Record, RawFileThatIsNotLanlIsAnError) {
  testing::TempDir dir;
  std::ofstream(dir / "x.raw") << "just text\n";
  EXPECT_THROW(ReadLanlRaw(dir / "x.raw"), core::InputError);
}

// Samples handed over by a caller (the Python package): the time base found, and a NaN strain
// or a time off the uniform grid named by its sample index.
TEST(StrainRecordOf, ChecksEachSampleAndNamesTheBadOne) {
  std::vector<double> t(100), e(100, 1e-4);
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = -1e-5 + 1e-7 * static_cast<double>(i);
  const BarRecord r = StrainRecordOf("arrays", t, e, e);
  EXPECT_DOUBLE_EQ(r.t0, -1e-5);
  EXPECT_NEAR(r.dt, 1e-7, 1e-20);
  EXPECT_EQ(r.size(), 100u);
  const auto bad_line = [&](std::vector<double> time, std::vector<double> inc) {
    try {
      StrainRecordOf("arrays", time, std::move(inc), std::vector<double>(time.size(), 0.0));
    } catch (const core::InputError& err) {
      return err.errors().at(0).where.line;
    }
    return -1;
  };
  std::vector<double> nan = e;
  nan[42] = std::nan("");
  EXPECT_EQ(bad_line(t, nan), 42);
  std::vector<double> gap = t;
  gap[70] += 0.6e-7;  // more than half a step off
  EXPECT_EQ(bad_line(gap, e), 70);
  EXPECT_EQ(bad_line(std::vector<double>(t.begin(), t.begin() + 50), e), 0);  // lengths differ
}

}  // namespace
}  // namespace rocklab::shpb
