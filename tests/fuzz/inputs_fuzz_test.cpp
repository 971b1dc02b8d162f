// Issue 18: a seeded mutator over every config kind and data format, each mutated input fed to
// the library path its subcommand takes (load, check, run), every outcome mapped to the exit
// code apps/main.cpp gives it: 0 done, 2 InputError, 1 NumericalError or RuntimeFailure. An
// input is the user's fault, so each must end in 0 or 2; any other exception (a ROCKLAB_CHECK's
// logic_error, a parser's own exception, bad_alloc) leaked an internal check to the user, and a
// signal ends the test. ROCKLAB_FUZZ_INPUTS sets the inputs per format (default 500; the ASan
// preset takes fewer). The unmutated input of each format runs first and must end in 0.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "calibrate/config.hpp"
#include "calibrate/dem_simulator.hpp"
#include "calibrate/problem.hpp"
#include "core/config.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/progress.hpp"
#include "dem/config.hpp"
#include "dem/plan.hpp"
#include "dem/scene.hpp"
#include "dic/config.hpp"
#include "dic/image.hpp"
#include "dic/sequence.hpp"
#include "dic/tracker.hpp"
#include "shpb/config.hpp"
#include "shpb/record.hpp"
#include "shpb/reduce.hpp"
#include "shpb/static_analysis.hpp"
#include "shpb/static_synth.hpp"
#include "shpb/virtual_bar.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab {
namespace {

const std::filesystem::path kSource(ROCKLAB_SOURCE_DIR);
const std::filesystem::path kShared(ROCKLAB_SHARED_DIR);

int Inputs() {
  const char* n = std::getenv("ROCKLAB_FUZZ_INPUTS");
  return n != nullptr ? std::max(1, std::atoi(n)) : 500;
}

std::string Read(const std::filesystem::path& p) { return core::ReadInputFile(p, "file"); }

void Write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

// What a user could type or a broken tool could leave: values of every wrong kind and extreme.
const std::vector<std::string> kTokens = {"0",
                                          "-1",
                                          "1",
                                          "-0.0",
                                          "1e300",
                                          "-1e300",
                                          "1e-300",
                                          "nan",
                                          "inf",
                                          "-inf",
                                          "2147483648",
                                          "-2147483649",
                                          "9223372036854775807",
                                          "0.5",
                                          "1e6",
                                          "1e-6",
                                          "\"\"",
                                          "\"x\"",
                                          "\"/\"",
                                          "\"/dev/null\"",
                                          "\"../../nowhere\"",
                                          "0.001",
                                          "100",
                                          "-5",
                                          "1e3",
                                          "2",
                                          "1e-3",
                                          "10000",
                                          "3",
                                          "0.9",
                                          "[]",
                                          "[1, 2]",
                                          "[[1, 2], [3]]",
                                          "{}",
                                          "{ a = 1 }",
                                          "true",
                                          "false",
                                          "1979-05-27",
                                          "\"\\u0000\"",
                                          "3.0e",
                                          ",",
                                          ";",
                                          "\t",
                                          "NaN",
                                          "1,5",
                                          "0x10",
                                          "=",
                                          "[",
                                          "\"",
                                          "#"};

// One mutation of `text`: a byte changed, a line dropped or doubled, a value or cell replaced,
// a number scaled by a power of ten, the text cut short or garbage inserted.
std::string Mutate(std::string text, std::mt19937_64& rng) {
  const auto pick = [&rng](std::size_t n) {
    return n == 0 ? 0 : static_cast<std::size_t>(rng() % n);
  };
  if (text.empty()) return kTokens[pick(kTokens.size())];
  std::vector<std::size_t> starts = {0};
  for (std::size_t i = 0; i + 1 < text.size(); ++i) {
    if (text[i] == '\n') starts.push_back(i + 1);
  }
  const std::size_t line = starts[pick(starts.size())];
  std::size_t end = text.find('\n', line);
  if (end == std::string::npos) end = text.size();
  // Mostly values a reader must judge (replaced, scaled, dropped); now and then bytes that break
  // the syntax.
  constexpr int kWeights[8] = {7, 12, 8, 35, 25, 4, 4, 5};
  int draw = static_cast<int>(rng() % 100), op = 0;
  while (draw >= kWeights[op]) draw -= kWeights[op++];
  switch (op) {
    case 0:
      text[pick(text.size())] = static_cast<char>(rng() % 256);
      break;
    case 1:
      text.erase(line, end - line);
      break;
    case 2:
      text.insert(line, text.substr(line, end - line + 1));
      break;
    case 3: {  // the value after '=', or a cell between separators
      const std::size_t eq = text.find('=', line);
      std::size_t from = eq != std::string::npos && eq < end ? eq + 1 : line;
      if (from == line) {
        for (std::size_t k = pick(4); k > 0; --k) {
          const std::size_t sep = text.find_first_of(",;\t", from);
          if (sep == std::string::npos || sep >= end) break;
          from = sep + 1;
        }
      }
      std::size_t to = text.find_first_of(",;\t\n#", from + 1);
      if (to == std::string::npos || to > end) to = end;
      text.replace(from, to - from, " " + kTokens[pick(kTokens.size())]);
      break;
    }
    case 4: {  // a number scaled by 10^k
      std::size_t at = text.find_first_of("0123456789", line);
      if (at == std::string::npos || at >= end) break;
      std::size_t stop = at;
      while (stop < text.size() &&
             std::string_view("0123456789.eE-+_").find(text[stop]) != std::string_view::npos)
        ++stop;
      text.insert(stop, fmt::format("e{}", static_cast<int>(pick(25)) - 12));
      break;
    }
    case 5:
      text.resize(pick(text.size()));
      break;
    case 6: {
      std::string junk(1 + pick(16), ' ');
      for (char& c : junk) c = static_cast<char>(rng() % 256);
      text.insert(pick(text.size()), junk);
      break;
    }
    default:
      text.insert(line, kTokens[pick(kTokens.size())] + "\n");
      break;
  }
  return text;
}

// The exit code apps/main.cpp gives the outcome of `run`; -1 for an exception that leaked.
int ExitCodeOf(const std::function<void()>& run, std::string& message) {
  try {
    run();
    return 0;
  } catch (const core::InputError& e) {
    message = e.what();
    return 2;
  } catch (const core::NumericalError& e) {
    message = e.what();
    return 1;
  } catch (const core::RuntimeFailure& e) {
    message = e.what();
    return 1;
  } catch (const std::exception& e) {
    message = e.what();
    return -1;
  }
}

// Feeds `inputs` mutations of `original` (file `name` in `dir`) to `run`; the original must pass.
void Fuzz(const testing::TempDir& dir, const std::string& name, const std::string& original,
          const std::function<void(const std::filesystem::path&)>& run, std::uint64_t seed,
          int inputs = Inputs()) {
  std::mt19937_64 rng(seed);
  const std::filesystem::path file = dir / name;
  std::map<int, int> codes;
  for (int k = -1; k < inputs; ++k) {
    std::string text = original;
    if (k >= 0) {
      const int draw = static_cast<int>(rng() % 10);
      for (int m = draw < 7 ? 1 : draw < 9 ? 2 : 3; m > 0; --m) text = Mutate(std::move(text), rng);
    }
    Write(file, text);
    std::string message;
    const int code = ExitCodeOf([&] { run(file); }, message);
    ++codes[code];
    if (k < 0) {
      ASSERT_EQ(code, 0) << name << " as made: " << message;
      continue;
    }
    EXPECT_TRUE(code == 0 || code == 2) << name << " mutation " << k << " ended with " << code
                                        << ": " << message << "\n--- input ---\n"
                                        << text.substr(0, 2000);
    if (code != 0 && code != 2) Write(dir / fmt::format("{}.failed-{}", name, k), text);
  }
  std::string tally;
  for (const auto& [code, n] : codes) tally += fmt::format(" exit {}: {}", code, n);
  ::testing::Test::RecordProperty(name, tally);
  std::cout << name << ":" << tally << '\n';
}

void Reduce(const std::filesystem::path& config) {
  const auto c = core::LoadConfig<shpb::ShpbConfig>(config);
  shpb::Reduce(c, shpb::LoadRecord(c));
}

const std::filesystem::path kBar = kSource / "data_synthetic/experiment/disc/virtual/bar";

TEST(Fuzz, ShpbConfig) {
  testing::TempDir dir;
  std::filesystem::copy_file(kBar / "signals.csv", dir / "signals.csv");
  Fuzz(dir, "shpb.toml", Read(kBar / "shpb.toml"), Reduce, 1);
}

TEST(Fuzz, GaugeRecordCsv) {
  testing::TempDir dir;
  Write(dir / "shpb.toml", Read(kBar / "shpb.toml"));
  Fuzz(
      dir, "signals.csv", Read(kBar / "signals.csv"),
      [&](const std::filesystem::path&) { Reduce(dir / "shpb.toml"); }, 2);
}

// The virtual bar simulates the specimen at every sample: a fifth of the inputs.
TEST(Fuzz, SynthShpbConfig) {
  testing::TempDir dir;
  Fuzz(
      dir, "synth.toml", Read(kSource / "data_synthetic/shpb/cylinder/synth.toml"),
      [](const std::filesystem::path& f) {
        shpb::RunVirtualTest(core::LoadConfig<shpb::SynthConfig>(f));
      },
      11, std::max(1, Inputs() / 5));
}

TEST(Fuzz, LanlRaw) {
  const std::filesystem::path raw =
      kShared / "data/lanl_hoppybar_cu/20061201_1148HE_CuOFE_273K.raw";
  if (!std::filesystem::exists(raw)) GTEST_SKIP() << "../shared/data is absent: " << raw;
  testing::TempDir dir;
  Fuzz(
      dir, "record.raw", Read(raw),
      [](const std::filesystem::path& f) {
        std::vector<std::string> notes;
        const shpb::ShpbConfig c = shpb::ConfigFromLanlRaw(f, notes);
        shpb::Reduce(c, shpb::LoadRecord(c));
      },
      3);
}

// A static record made by the synthetic generator, as `rocklab synth static` writes it.
void MakeStatic(const testing::TempDir& dir, const std::string& kind) {
  const auto synth = core::LoadConfig<shpb::StaticSynthConfig>(kSource / "data_synthetic/static" /
                                                               kind / "synth.toml");
  const shpb::StaticRecord r = shpb::MakeStaticRecord(synth);
  std::vector<double> gauge(r.strain_a.size());
  for (std::size_t i = 0; i < gauge.size(); ++i) gauge[i] = -r.strain_a[i];
  const std::vector<core::CsvOutColumn> uct = {
      {"force_N", r.force}, {"axial_strain", r.strain_a}, {"lateral_strain", r.strain_b}};
  const std::vector<core::CsvOutColumn> bdt = {{"force_N", r.force}, {"horizontal_strain", gauge}};
  core::WriteCsv(dir / "data.csv", kind == "uct" ? uct : bdt);
  Write(dir / "static.toml", shpb::StaticConfigToml(synth, "data.csv"));
}

TEST(Fuzz, StaticConfigsAndRecords) {
  for (const std::string kind : {"uct", "bdt"}) {
    testing::TempDir dir;
    MakeStatic(dir, kind);
    const auto analyse = [kind](const std::filesystem::path& config) {
      const auto c = core::LoadConfig<shpb::StaticConfig>(config);
      if (kind == "uct") {
        shpb::AnalyseUct(c);
      } else {
        shpb::AnalyseBdt(c);
      }
    };
    Fuzz(dir, "static.toml", Read(dir / "static.toml"), analyse, 4);
    MakeStatic(dir, kind);
    Fuzz(
        dir, "data.csv", Read(dir / "data.csv"),
        [&](const std::filesystem::path&) { analyse(dir / "static.toml"); }, 5);
  }
}

const std::filesystem::path kCamera = kSource / "data_synthetic/experiment/disc/virtual/camera";

void Track(const std::filesystem::path& config) {
  auto c = core::LoadConfig<dic::DicConfig>(config);
  c.roi.LoadMask();
  const auto frames = dic::LoadSequence(c.images).frames;
  c.CheckFrames(frames.front().width, frames.front().height);
  core::NullProgress progress;
  dic::Track(c, frames, progress);
}

void TwoFrames(const testing::TempDir& dir) {
  std::filesystem::create_directory(dir / "frames");
  for (const char* f : {"frame_0000.png", "frame_0030.png"}) {
    std::filesystem::copy_file(kCamera / "frames" / f, dir / "frames" / f,
                               std::filesystem::copy_options::overwrite_existing);
  }
}

TEST(Fuzz, DicConfig) {
  testing::TempDir dir;
  TwoFrames(dir);
  Fuzz(dir, "dic.toml", Read(kCamera / "dic.toml"), Track, 6);
}

TEST(Fuzz, PngFrames) {
  testing::TempDir dir;
  TwoFrames(dir);
  Write(dir / "dic.toml", Read(kCamera / "dic.toml"));
  Fuzz(
      dir, "frames/frame_0030.png", Read(kCamera / "frames/frame_0030.png"),
      [&](const std::filesystem::path&) { Track(dir / "dic.toml"); }, 7);
}

// A one-layer disc of some 80 spheres: a whole run to its post-peak drop in a few ms.
constexpr const char* kScene = R"([scene]
kind = "bdt"
[specimen]
diameter = 0.01
thickness = 0.001
particle_radius = 0.0005
packing = "hcp"
seed = 3
[contact]
normal_stiffness = 1.2e7
stiffness_ratio = 2.5
friction = 0.5
damping = 0.7
[bond]
normal_stiffness = 1.5e13
shear_stiffness = 6.0e12
tensile_strength = 10e6
shear_strength = 20e6
[loading]
platen_velocity = 0.1
platen_friction = 0.5
stop_fraction = 0.5
max_strain = 0.02
[output]
history_every = 20
vtk = false
)";

TEST(Fuzz, DemScene) {
  testing::TempDir dir;
  Fuzz(
      dir, "scene.toml", kScene,
      [](const std::filesystem::path& f) {
        const auto c = core::LoadConfig<dem::SceneConfig>(f);
        dem::CostLimits limits;
        limits.max_cpu_seconds = 0.5;  // the fuzz's budget: a dearer valid scene is refused as
                                       // `rocklab dem run` refuses a long one
        dem::CheckedPlan(c, limits);
        core::NullProgress progress;
        dem::RunScene(c, progress);
      },
      8);
}

TEST(Fuzz, CalibrationConfig) {
  testing::TempDir dir;
  const std::filesystem::path cal = kSource / "data_synthetic/calibrate/bdt";
  std::filesystem::copy_file(cal / "scene.toml", dir / "scene.toml");
  Fuzz(
      dir, "calibrate.toml", Read(cal / "calibrate.toml"),
      [](const std::filesystem::path& f) {
        const auto c =
            core::ParseConfig<calibrate::CalibrationConfig>(core::ConfigDocument::Load(f));
        calibrate::DemSimulator check(calibrate::TargetsOf(c), calibrate::ParametersOf(c));
      },
      9);
}

TEST(Fuzz, CalibrationJournal) {
  testing::TempDir dir;
  const calibrate::Journal journal(dir / "journal.jsonl");
  for (std::size_t k = 0; k < 6; ++k) {
    calibrate::Evaluation e;
    e.index = k;
    e.stage = calibrate::Stage::kDesign;
    e.unit = {0.1 * static_cast<double>(k), 0.5};
    e.values = {1e6 * static_cast<double>(k + 1), 0.5};
    e.ok = k != 3;
    e.failure = k == 3 ? "the DEM run's process died of signal 11" : "";
    e.mean = {6e6, 4e6};
    e.spread = {1e5, 2e5};
    e.objective = 1.5;
    e.wall_time = 0.2;
    journal.Append(e);
  }
  Fuzz(
      dir, "journal.jsonl", Read(dir / "journal.jsonl"),
      [](const std::filesystem::path& f) {
        std::vector<std::string> notes;
        calibrate::Journal(f).Load(&notes);
      },
      10);
}

}  // namespace
}  // namespace rocklab
