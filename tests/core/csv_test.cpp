#include "core/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::core {
namespace {

std::vector<Error> ErrorsOf(std::string_view text, const CsvReadOptions& options = {}) {
  try {
    ParseCsv(text, "sig.csv", options);
  } catch (const InputError& e) {
    return e.errors();
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

TEST(CsvHeader, SplitsNamesAndUnits) {
  EXPECT_EQ(ParseHeaderCell("time_s").name, "time");
  EXPECT_EQ(ParseHeaderCell("time_s").unit, "s");
  EXPECT_EQ(ParseHeaderCell("stress_MPa").unit, "MPa");
  EXPECT_EQ(ParseHeaderCell("incident_bar_V").name, "incident_bar");
  EXPECT_EQ(ParseHeaderCell("strain_rate_per_s").unit, "1/s");
  EXPECT_EQ(ParseHeaderCell("strain_rate_per_s").name, "strain_rate");
  EXPECT_EQ(ParseHeaderCell("force (kN)").name, "force");
  EXPECT_EQ(ParseHeaderCell("force (kN)").unit, "kN");
  EXPECT_EQ(ParseHeaderCell("disp [mm]").unit, "mm");
  // A trailing word that is not a unit stays part of the name.
  EXPECT_EQ(ParseHeaderCell("incident_bar").name, "incident_bar");
  EXPECT_EQ(ParseHeaderCell("incident_bar").unit, "");
  EXPECT_EQ(ParseHeaderCell("strain").unit, "");
}

TEST(Csv, DetectsCommaSemicolonAndTab) {
  for (const char* text : {"t_s,a\n0,1\n1,2\n", "t_s;a\n0;1\n1;2\n", "t_s\ta\n0\t1\n1\t2\n"}) {
    const CsvTable t = ParseCsv(text, "x.csv");
    ASSERT_EQ(t.cols(), 2u) << text;
    ASSERT_EQ(t.rows(), 2u);
    EXPECT_DOUBLE_EQ(t.Column("a")[1], 2.0);
    EXPECT_DOUBLE_EQ(t.Column("t")[1], 1.0);  // by name without unit
    EXPECT_DOUBLE_EQ(t.Column("t_s")[1], 1.0);
  }
}

TEST(Csv, ReadsDecimalCommaInSemicolonFiles) {
  const CsvTable t = ParseCsv("time_s;u_V\n0,5;-1,25e-3\n1,0;2\n", "eu.csv");
  EXPECT_EQ(t.delimiter(), ';');
  EXPECT_TRUE(t.decimal_comma());
  EXPECT_DOUBLE_EQ(t.Column("time")[0], 0.5);
  EXPECT_DOUBLE_EQ(t.Column("u")[0], -1.25e-3);
}

TEST(Csv, SkipsCommentsBlankLinesAndCrLf) {
  const CsvTable t =
      ParseCsv("# scope export\r\ntime_s,v\r\n\r\n0,1\r\n# marker\r\n1,+2\r\n", "x.csv");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.LineOfRow(0), 4);
  EXPECT_EQ(t.LineOfRow(1), 6);
  EXPECT_DOUBLE_EQ(t.Column("v")[1], 2.0);
}

TEST(Csv, BadCellsReportedWithLineAndColumn) {
  const auto errors = ErrorsOf("time_s,incident,transmitted\n0,1,2\n1,abc,3\n2,4,nan\n3,,5\n");
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0].ToString(), "sig.csv:3: column 2 'incident': 'abc': a number");
  EXPECT_EQ(errors[1].where.line, 4);
  EXPECT_EQ(errors[1].where.column, 3);
  EXPECT_EQ(errors[1].where.key, "transmitted");
  EXPECT_EQ(errors[1].expected, "a finite number");  // NaN is a bad cell by default
  EXPECT_EQ(errors[2].what, "empty cell");
}

TEST(Csv, NanCellsAllowedWhenAsked) {
  CsvReadOptions options;
  options.allow_nan = true;
  const CsvTable t = ParseCsv("a,b\n1,nan\n2,\n", "x.csv", options);
  EXPECT_TRUE(std::isnan(t.Column("b")[0]));
  EXPECT_TRUE(std::isnan(t.Column("b")[1]));
}

TEST(Csv, InfinityAndOverflowAreBadCells) {
  const auto errors = ErrorsOf("a\ninf\n1e400\n1e-320\n");
  ASSERT_EQ(errors.size(), 2u);  // 1e-320 is a denormal: a number
  EXPECT_EQ(errors[0].where.line, 2);
  EXPECT_EQ(errors[1].where.line, 3);
}

TEST(Csv, RaggedRowNamesCounts) {
  const auto errors = ErrorsOf("a,b,c\n1,2,3\n1,2\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].ToString(), "sig.csv:3: row has 2 cells: 3 cells, as the header has");
}

TEST(Csv, TrailingDelimitersIgnored) {
  const CsvTable t = ParseCsv("a,b,\n1,2,\n3,4,\n", "x.csv");
  EXPECT_EQ(t.cols(), 2u);
  EXPECT_DOUBLE_EQ(t.Column("b")[1], 4.0);
}

TEST(Csv, ManyBadCellsAreCountedBeyondTheListed) {
  std::string text = "a\n";
  for (int i = 0; i < 50; ++i) text += "x\n";
  CsvReadOptions options;
  options.max_reported_errors = 5;
  const auto errors = ErrorsOf(text, options);
  ASSERT_EQ(errors.size(), 6u);
  EXPECT_EQ(errors.back().what, "45 more bad cells not listed");
}

TEST(Csv, MissingColumnListsColumnsAndSuggests) {
  const CsvTable t = ParseCsv("time_s,incident,transmitted\n0,1,2\n", "sig.csv");
  try {
    t.Column("incidnet");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string m = e.errors().at(0).ToString();
    EXPECT_NE(m.find("no column 'incidnet'"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean 'incident'?"), std::string::npos) << m;
  }
}

TEST(Csv, NumericFirstRowIsNotAHeader) {
  const auto errors = ErrorsOf("1,2\n3,4\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].what.find("holds numbers"), std::string::npos);
  CsvReadOptions options;
  options.has_header = false;
  const CsvTable t = ParseCsv("1,2\n3,4\n", "x.csv", options);
  EXPECT_DOUBLE_EQ(t.Column("col2")[1], 4.0);
}

TEST(Csv, EmptyAndHeaderOnlyFilesAreErrors) {
  EXPECT_THROW(ParseCsv("# nothing\n\n", "x.csv"), InputError);
  EXPECT_THROW(ParseCsv("a,b\n", "x.csv"), InputError);
  EXPECT_THROW(ReadCsv("/nonexistent/x.csv"), InputError);
}

TEST(Csv, WriteThenReadRoundTripsExactly) {
  testing::TempDir dir;
  const std::vector<double> t = {0.0, 1e-7, 2.5e-7, 1.0 / 3.0};
  const std::vector<double> s = {-1.5e8, 3.14159265358979, 0.1, 6.02214076e23};
  const std::vector<CsvOutColumn> cols = {{"time_s", t}, {"stress_Pa", s}};
  WriteCsv(dir / "h.csv", cols);
  const CsvTable back = ReadCsv(dir / "h.csv");
  EXPECT_EQ(back.Info("stress").unit, "Pa");
  EXPECT_EQ(back.Column("time"), t);  // shortest round-trip formatting: bit-exact
  EXPECT_EQ(back.Column("stress"), s);
}

// The epoxy SHPB record of ../shared/data (see its README): 20000 rows, 80 ns sampling.
TEST(Csv, ReadsRealScopeExport) {
  const std::filesystem::path file =
      std::filesystem::path(ROCKLAB_SHARED_DIR) /
      "data/epoxy_shpb_sample01/scope_ch1_incident_ch3_transmitted.csv";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "../shared/data is absent: " << file;
  const CsvTable t = ReadCsv(file);
  ASSERT_EQ(t.rows(), 20000u);
  EXPECT_EQ(t.Info("incident_bar").unit, "V");
  const auto& time = t.Column("time");
  // The time cells are rounded to 10 digits: the interval shows over the whole record.
  EXPECT_NEAR((time.back() - time.front()) / 19999.0, 8.0e-8, 1e-13);
  EXPECT_NEAR(time.front(), -1.976000058e-04, 1e-15);
}

}  // namespace
}  // namespace rocklab::core
