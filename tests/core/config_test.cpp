#include "core/config.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/temp_dir.hpp"

namespace rocklab::core {

enum class Reference { kFixed, kIncremental, kAuto };

template <>
struct EnumNames<Reference> {
  static constexpr std::array<std::pair<Reference, std::string_view>, 3> kValues{
      {{Reference::kFixed, "fixed"},
       {Reference::kIncremental, "incremental"},
       {Reference::kAuto, "auto"}}};
};

namespace {

struct Grid {
  int subset_radius = 10;  // px
  double step = 5.0;       // px
  Reference reference = Reference::kIncremental;
  std::vector<double> weights;
  static void Describe(Schema<Grid>& s) {
    s.Field("subset_radius", &Grid::subset_radius, "half width of a subset").Unit("px").Min(1);
    s.Field("step", &Grid::step, "distance between points").Unit("px").Above(0);
    s.Field("reference", &Grid::reference, "reference frame policy");
    s.Field("weights", &Grid::weights, "per-point weights").Min(0);
  }
};

struct Bars {
  double youngs_modulus = 0.0;       // Pa
  double density = 0.0;              // kg/m^3
  std::optional<double> wave_speed;  // m/s
  static void Describe(Schema<Bars>& s) {
    s.Field("youngs_modulus", &Bars::youngs_modulus, "Young's modulus")
        .Unit("Pa")
        .Required()
        .Above(0);
    s.Field("density", &Bars::density, "density").Unit("kg/m^3").Required().Above(0);
    s.Field("wave_speed", &Bars::wave_speed, "bar wave speed").Unit("m/s").Above(0);
  }
};

struct Gauge {
  std::string name;
  std::array<double, 2> start{};
  static void Describe(Schema<Gauge>& s) {
    s.Field("name", &Gauge::name, "gauge name").Required().NonEmpty();
    s.Field("start", &Gauge::start, "start point").Unit("px");
  }
};

struct Crack {
  double time = 0.0;  // s
  static void Describe(Schema<Crack>& s) {
    s.Field("time", &Crack::time, "crack time").Unit("s").Required();
  }
};

struct Window {
  double start = 0.0;  // s
  double end = 1.0;    // s
  static void Describe(Schema<Window>& s) {
    s.Field("start", &Window::start, "window start").Unit("s");
    s.Field("end", &Window::end, "window end").Unit("s");
  }
  void Validate(TableChecker& check) const {
    if (!(end > start)) check.Fail("end", check.Dotted("end") + " <= start", "must be after start");
  }
};

struct Config {
  std::string kind = "cylinder";
  std::filesystem::path file;
  Grid grid;
  Bars bars;
  std::optional<Crack> crack;
  Window window;
  std::vector<Gauge> gauge;
  static void Describe(Schema<Config>& s) {
    s.Field("kind", &Config::kind, "specimen kind").OneOf({"cylinder", "disc"});
    s.Field("file", &Config::file, "signal file");
    s.Table("grid", &Config::grid, "correlation grid");
    s.Table("bars", &Config::bars, "bar properties", /*required=*/true);
    s.Table("crack", &Config::crack, "crack time from DIC");
    s.Table("window", &Config::window, "analysis window");
    s.TableArray("gauge", &Config::gauge, "virtual gauges");
  }
};

constexpr std::string_view kValid = R"(
kind = "disc"
file = "data/signals.csv"
[grid]
subset_radius = 12
reference = "auto"
weights = [1, 0.5]
[bars]
youngs_modulus = 190e9
density = 8000
[crack]
time = 1.5e-4
[[gauge]]
name = "centre"
start = [108.0, 128.0]
[[gauge]]
name = "edge"
)";

Config Parse(std::string_view text) {
  return ParseConfig<Config>(ConfigDocument::Parse(text, "test.toml", "/cfg"));
}

// The messages of the InputError that parsing `text` throws.
std::vector<std::string> Messages(std::string_view text) {
  try {
    Parse(text);
  } catch (const InputError& e) {
    std::vector<std::string> out;
    for (const auto& err : e.errors()) out.push_back(err.ToString());
    return out;
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

bool AnyContains(const std::vector<std::string>& messages, std::string_view text) {
  for (const auto& m : messages) {
    if (m.find(text) != std::string::npos) return true;
  }
  return false;
}

std::string Joined(const std::vector<std::string>& messages) {
  std::string out;
  for (const auto& m : messages) out += m + "\n";
  return out;
}

TEST(Config, ReadsValuesDefaultsNestedTablesAndArrays) {
  const Config c = Parse(kValid);
  EXPECT_EQ(c.kind, "disc");
  EXPECT_EQ(c.file, std::filesystem::path("/cfg/data/signals.csv"));  // relative to the config
  EXPECT_EQ(c.grid.subset_radius, 12);
  EXPECT_DOUBLE_EQ(c.grid.step, 5.0);  // in-class default
  EXPECT_EQ(c.grid.reference, Reference::kAuto);
  EXPECT_EQ(c.grid.weights, (std::vector<double>{1.0, 0.5}));
  EXPECT_DOUBLE_EQ(c.bars.youngs_modulus, 190e9);
  EXPECT_DOUBLE_EQ(c.bars.density, 8000.0);  // TOML integer accepted for a number
  EXPECT_FALSE(c.bars.wave_speed.has_value());
  ASSERT_TRUE(c.crack.has_value());
  EXPECT_DOUBLE_EQ(c.crack->time, 1.5e-4);
  ASSERT_EQ(c.gauge.size(), 2u);
  EXPECT_EQ(c.gauge[0].name, "centre");
  EXPECT_DOUBLE_EQ(c.gauge[0].start[1], 128.0);
  EXPECT_EQ(c.gauge[1].name, "edge");
}

TEST(Config, AbsentOptionalTableStaysUnset) {
  const Config c = Parse("[bars]\nyoungs_modulus = 1e9\ndensity = 1000\n");
  EXPECT_FALSE(c.crack.has_value());
  EXPECT_TRUE(c.gauge.empty());
}

TEST(Config, MissingRequiredKeyNamesKeyUnitAndLine) {
  const auto m = Messages("kind = \"disc\"\n\n[bars]\nyoungs_modulus = 1e9\n");
  ASSERT_EQ(m.size(), 1u) << Joined(m);
  EXPECT_EQ(
      m[0],
      "test.toml:3: missing required key 'bars.density': expected number in kg/m^3 (density)");
}

TEST(Config, MissingRequiredTable) {
  const auto m = Messages("kind = \"disc\"\n");
  ASSERT_EQ(m.size(), 1u) << Joined(m);
  EXPECT_NE(m[0].find("missing required table [bars]"), std::string::npos) << m[0];
}

TEST(Config, WrongTypeNamesValueAndExpectation) {
  const auto m = Messages("[bars]\nyoungs_modulus = \"steel\"\ndensity = 8000\n");
  ASSERT_EQ(m.size(), 1u) << Joined(m);
  EXPECT_EQ(m[0], "test.toml:2: bars.youngs_modulus = \"steel\": expected a number (Pa)");
}

TEST(Config, OutOfRangeNamesRule) {
  const auto m =
      Messages("[bars]\nyoungs_modulus = -1\ndensity = 8000\n[grid]\nsubset_radius = 0\n");
  ASSERT_EQ(m.size(), 2u) << Joined(m);
  EXPECT_EQ(m[0], "test.toml:2: bars.youngs_modulus = -1: must be > 0");
  EXPECT_EQ(m[1], "test.toml:5: grid.subset_radius = 0: must be >= 1");
}

TEST(Config, RangeRuleAppliesToEveryArrayElement) {
  const auto m = Messages("[bars]\nyoungs_modulus = 1\ndensity = 1\n[grid]\nweights = [1, -2]\n");
  ASSERT_EQ(m.size(), 1u) << Joined(m);
  EXPECT_NE(m[0].find("grid.weights = [ 1, -2 ]: must be >= 0"), std::string::npos) << m[0];
}

TEST(Config, UnknownKeySuggestsNearestName) {
  const auto m = Messages("[grid]\nsbset_radius = 10\n[bars]\nyoungs_modulus = 1\ndensity = 1\n");
  ASSERT_EQ(m.size(), 1u) << Joined(m);
  EXPECT_EQ(m[0],
            "test.toml:2: unknown key 'sbset_radius' in [grid]; did you mean 'subset_radius'?");
}

TEST(Config, UnknownKeyFarFromEveryNameListsValidKeys) {
  const auto m = Messages("[grid]\nzzzzzzzz = 1\n[bars]\nyoungs_modulus = 1\ndensity = 1\n");
  ASSERT_EQ(m.size(), 1u) << Joined(m);
  EXPECT_NE(m[0].find("valid keys: 'subset_radius', 'step', 'reference' and 'weights'"),
            std::string::npos)
      << m[0];
}

TEST(Config, UnknownTableSuggestsNearestTable) {
  const auto m = Messages("[gird]\nstep = 1\n[bars]\nyoungs_modulus = 1\ndensity = 1\n");
  ASSERT_EQ(m.size(), 1u) << Joined(m);
  EXPECT_NE(m[0].find("unknown table [gird]; did you mean [grid]?"), std::string::npos) << m[0];
}

TEST(Config, EnumAndChoiceErrorsListChoicesAndSuggest) {
  const auto m = Messages(
      "kind = \"disk\"\n[grid]\nreference = \"incremntal\"\n[bars]\nyoungs_modulus = 1\ndensity = "
      "1\n");
  ASSERT_EQ(m.size(), 2u) << Joined(m);
  EXPECT_NE(
      m[0].find("kind = \"disk\": expected one of \"cylinder\" \"disc\"; did you mean \"disc\"?"),
      std::string::npos)
      << m[0];
  EXPECT_NE(m[1].find("did you mean \"incremental\"?"), std::string::npos) << m[1];
}

TEST(Config, AllProblemsReportedTogether) {
  const auto m = Messages(R"(
kind = 3
[grid]
step = 0
sbset_radius = 1
[bars]
density = -5
[[gauge]]
start = [1.0]
)");
  // kind type, step range, unknown key, missing youngs_modulus, density range, gauge name
  // missing, gauge start length.
  EXPECT_EQ(m.size(), 7u) << Joined(m);
  EXPECT_TRUE(AnyContains(m, "gauge[0].name")) << Joined(m);
  EXPECT_TRUE(AnyContains(m, "gauge[0].start = [ 1.0 ]: expected array of 2 number (px)"))
      << Joined(m);
}

TEST(Config, CrossKeyValidationRunsAfterKeysAreValid) {
  const auto m =
      Messages("[bars]\nyoungs_modulus = 1\ndensity = 1\n[window]\nstart = 2.0\nend = 1.0\n");
  ASSERT_EQ(m.size(), 1u) << Joined(m);
  EXPECT_EQ(m[0], "test.toml:6: window.end <= start: must be after start");
}

TEST(Config, IntegerFieldRejectsFractionsAcceptsIntegralFloats) {
  const auto m = Messages("[grid]\nsubset_radius = 2.5\n[bars]\nyoungs_modulus = 1\ndensity = 1\n");
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NE(m[0].find("expected an integer"), std::string::npos) << m[0];
  const Config c = Parse("[grid]\nsubset_radius = 7.0\n[bars]\nyoungs_modulus = 1\ndensity = 1\n");
  EXPECT_EQ(c.grid.subset_radius, 7);
}

TEST(Config, NonFiniteNumbersRejected) {
  const auto m = Messages("[bars]\nyoungs_modulus = nan\ndensity = inf\n");
  ASSERT_EQ(m.size(), 2u) << Joined(m);
  EXPECT_NE(m[0].find("expected a finite number"), std::string::npos) << m[0];
}

TEST(Config, SyntaxErrorGivesLine) {
  try {
    Parse("[bars]\nyoungs_modulus = = 3\n");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.errors().size(), 1u);
    EXPECT_EQ(e.errors()[0].where.line, 2);
    EXPECT_NE(e.errors()[0].ToString().find("TOML syntax error"), std::string::npos);
  }
}

TEST(Config, MissingFileIsInputError) {
  EXPECT_THROW(ConfigDocument::Load("/nonexistent/rocklab.toml"), InputError);
}

TEST(Config, LoadResolvesPathsAgainstConfigFolder) {
  testing::TempDir dir;
  std::ofstream(dir / "c.toml") << "file = \"sig.csv\"\n[bars]\nyoungs_modulus = 1\ndensity = 1\n";
  const Config c = LoadConfig<Config>(dir / "c.toml");
  EXPECT_EQ(c.file, (dir.path() / "sig.csv").lexically_normal());
}

TEST(Config, EchoIncludesDefaultsAndRoundTripsThroughToml) {
  const Config c = Parse(kValid);
  const nlohmann::json j = ConfigToJson(c);
  EXPECT_EQ(j["grid"]["step"], 5.0);
  EXPECT_EQ(j["grid"]["reference"], "auto");
  EXPECT_EQ(j["bars"]["wave_speed"], nullptr);
  EXPECT_EQ(j["gauge"][0]["name"], "centre");
  EXPECT_EQ(j["crack"]["time"], 1.5e-4);
}

// ConfigToToml writes what a person would: keys off their defaults and required ones (a
// required Crack.time of 0, its default, is still written), a set optional table even when
// empty, arrays of tables, escaped strings, nothing of an unset optional; reading it back gives
// the same effective configuration.
TEST(Config, WrittenTomlHoldsOnlyWhatDiffersAndReadsBack) {
  Config c = Parse(kValid);
  c.crack = Crack{};  // time = 0: required, at its default
  c.gauge[1].name = "quote \" and \\ back";
  const std::string text = ConfigToToml(c, "two\nlines");
  EXPECT_EQ(text.rfind("# two\n# lines\n", 0), 0u) << text;
  EXPECT_NE(text.find("[crack]\ntime = 0.0\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("step"), std::string::npos) << text;        // at its default
  EXPECT_EQ(text.find("wave_speed"), std::string::npos) << text;  // unset
  EXPECT_EQ(text.find("[window]"), std::string::npos) << text;    // all defaults
  EXPECT_NE(text.find("youngs_modulus = 190000000000.0"), std::string::npos) << text;
  EXPECT_NE(text.find("weights = [1.0, 0.5]"), std::string::npos) << text;
  const Config again = ParseConfig<Config>(ConfigDocument::Parse(text, "written.toml", "/cfg"));
  EXPECT_EQ(ConfigToJson(again), ConfigToJson(c)) << text;
  EXPECT_EQ(again.gauge[1].name, "quote \" and \\ back");
  c.crack.reset();
  EXPECT_EQ(ConfigToToml(c).find("[crack]"), std::string::npos);
}

TEST(Config, EnumStringsRoundTrip) {
  for (const auto& [value, name] : EnumNames<Reference>::kValues) {
    EXPECT_EQ(EnumToString(value), name);
    EXPECT_EQ(EnumFromString<Reference>(name), value);
  }
  EXPECT_FALSE(EnumFromString<Reference>("Fixed").has_value());  // case matters
}

TEST(Config, MarkdownDocumentsEveryKeyWithUnitAndDefault) {
  const std::string md = SchemaOf<Config>().Markdown();
  EXPECT_NE(
      md.find(
          "| `grid.subset_radius` | integer | `10` | px | must be >= 1 | half width of a subset |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| `bars.youngs_modulus` | number | required | Pa | must be > 0 |"),
            std::string::npos);
  EXPECT_NE(md.find("| `[[gauge]]` |"), std::string::npos);
  EXPECT_NE(md.find("`gauge[].name`"), std::string::npos);
  EXPECT_NE(md.find("one of \"fixed\" \"incremental\" \"auto\""), std::string::npos);
}

}  // namespace
}  // namespace rocklab::core
