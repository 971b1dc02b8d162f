// The calibration problem and search (issue 7), against analytic simulators with known answers.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "calibrate/config.hpp"
#include "calibrate/dem_simulator.hpp"
#include "calibrate/history.hpp"
#include "calibrate/overrides.hpp"
#include "calibrate/problem.hpp"
#include "calibrate/strategy.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/hdf5_io.hpp"
#include "core/input_file.hpp"
#include "core/progress.hpp"

namespace rocklab::calibrate {
namespace {

std::filesystem::path Scratch(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("rocklab_calibrate_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

TEST(Calibrate, ParametersMapTheUnitCube) {
  const Parameter lin{"a", 2, 6, Scaling::kLinear}, log{"b", 1e6, 1e8, Scaling::kLog};
  EXPECT_DOUBLE_EQ(lin.FromUnit(0.25), 3.0);
  EXPECT_DOUBLE_EQ(lin.ToUnit(5.0), 0.75);
  EXPECT_NEAR(log.FromUnit(0.5), 1e7, 1e-3);  // the geometric middle
  EXPECT_NEAR(log.ToUnit(log.FromUnit(0.3)), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(lin.FromUnit(1.5), 6.0);  // clamped to the bounds
}

TEST(Calibrate, OverridesSetAnyKey) {
  const auto scene = Scratch("scene.toml");
  std::ofstream(scene) << "[bond]\nnormal_stiffness = 1e13\ntensile_strength = 5e6\n";
  const std::string text = OverrideScene(
      scene, {{"bond.tensile_strength", 8e6}, {"weibull.tensile_strength.shape", 3.5}});
  const toml::table t = toml::parse(text);
  EXPECT_DOUBLE_EQ(t["bond"]["tensile_strength"].value_or(0.0), 8e6);
  EXPECT_DOUBLE_EQ(t["bond"]["normal_stiffness"].value_or(0.0), 1e13);             // untouched
  EXPECT_DOUBLE_EQ(t["weibull"]["tensile_strength"]["shape"].value_or(0.0), 3.5);  // tables made
  EXPECT_THROW(OverrideScene(scene, {{"bond.tensile_strength.x", 1.0}}), core::InputError);
  EXPECT_THROW(OverrideScene(Scratch("missing.toml"), {{"a", 1.0}}), core::InputError);
}

// A ratio as a parameter: ks = 2.5 x kn goes to the scene as the product, its own key; a
// relative_to naming no earlier parameter is refused by the config's check.
TEST(Calibrate, RelativeParametersAreMultiplesOfAnother) {
  const std::vector<Parameter> p{
      {"bond.normal_stiffness", 1e13, 1e14, Scaling::kLog, ""},
      {"bond.shear_stiffness", 0.5, 4, Scaling::kLog, "bond.normal_stiffness"}};
  const Overrides v = SceneValues(p, {4e13, 2.5});
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[1].first, "bond.shear_stiffness");
  EXPECT_DOUBLE_EQ(v[1].second, 1e14);
  EXPECT_EQ(p[1].Label(), "bond.shear_stiffness/bond.normal_stiffness");
  const auto parse = [](const std::string& text) {
    return core::ParseConfig<CalibrationConfig>(
        core::ConfigDocument::Parse(text, "calibrate.toml", "/cfg"));
  };
  const std::string target =
      "[[target]]\nscene = \"s.toml\"\nfield = \"peak_stress_Pa\"\nvalue = 1\nuncertainty = 1\n";
  const std::string kn = "[[parameter]]\nkey = \"bond.normal_stiffness\"\nmin = 1\nmax = 2\n";
  const std::string ks =
      "[[parameter]]\nkey = \"bond.shear_stiffness\"\nmin = 1\nmax = 2\nrelative_to = "
      "\"bond.normal_stiffness\"\n";
  EXPECT_EQ(parse(kn + ks + target).parameter[1].relative_to, "bond.normal_stiffness");
  EXPECT_THROW(parse(ks + kn + target), core::InputError);  // the base comes after it
}

// A tie holds a key at a fixed multiple of a parameter's scene value, a multiple's included: kn
// 4e13 Pa/m with the contact tied at 8e-7 m^2 gives 3.2e7 N/m, ks = 2.5 kn = 1e14 with a tie of
// 0.5 gives 5e13 (the products by hand). A tie to no parameter, or of a key a parameter or another
// tie sets, is refused saying which.
TEST(Calibrate, TiesFollowTheirParameter) {
  const auto parse = [](const std::string& text) {
    return core::ParseConfig<CalibrationConfig>(
        core::ConfigDocument::Parse(text, "calibrate.toml", "/cfg"));
  };
  const std::string target =
      "[[target]]\nscene = \"s.toml\"\nfield = \"peak_stress_Pa\"\nvalue = 1\nuncertainty = 1\n";
  const std::string params =
      "[[parameter]]\nkey = \"bond.normal_stiffness\"\nmin = 1e13\nmax = 1e14\n"
      "[[parameter]]\nkey = \"bond.shear_stiffness\"\nmin = 1\nmax = 2\nrelative_to = "
      "\"bond.normal_stiffness\"\n";
  const auto tie = [](const std::string& key, const std::string& to, double ratio) {
    return fmt::format("[[tie]]\nkey = \"{}\"\nto = \"{}\"\nratio = {}\n", key, to, ratio);
  };
  const CalibrationConfig c =
      parse(params + tie("contact.normal_stiffness", "bond.normal_stiffness", 8e-7) +
            tie("flat_joint.shear_stiffness", "bond.shear_stiffness", 0.5) + target);
  const Overrides v = SceneValues(ParametersOf(c), {4e13, 2.5});
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[2].first, "contact.normal_stiffness");
  EXPECT_DOUBLE_EQ(v[2].second, 3.2e7);
  EXPECT_EQ(v[3].first, "flat_joint.shear_stiffness");
  EXPECT_DOUBLE_EQ(v[3].second, 5e13);
  const auto refused = [&](const std::string& text, const std::string& says) {
    try {
      parse(text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused(params + tie("contact.normal_stiffness", "bond.tensile_strength", 1) + target,
          "to = \"bond.tensile_strength\" is no parameter's key");
  refused(params + tie("bond.shear_stiffness", "bond.normal_stiffness", 1) + target,
          "the key is set twice");
  refused(params + tie("contact.normal_stiffness", "bond.normal_stiffness", 1) +
              tie("contact.normal_stiffness", "bond.shear_stiffness", 1) + target,
          "the key is set twice");
  refused(params + tie("contact.normal_stiffness", "bond.normal_stiffness", 0) + target, "ratio");
}

// Every committed calibration config loads, and each of its targets' scenes takes its keys, the
// ties' included (the check a calibration makes before it runs anything; no DEM run). The rock
// configs tie the contact stiffness at 8e-7 m^2: 8e-7 x the middle of kn's log bounds,
// sqrt(1.5e13 x 2e14), in the scene the check reads.
TEST(Calibrate, TheCommittedConfigsTakeTheirKeys) {
  const std::filesystem::path root =
      std::filesystem::path(ROCKLAB_SOURCE_DIR) / "data_synthetic/calibrate";
  int configs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(root)) {
    const std::filesystem::path file = entry.path() / "calibrate.toml";
    if (!std::filesystem::exists(file)) continue;
    SCOPED_TRACE(file.string());
    const auto c = core::LoadConfig<CalibrationConfig>(file);
    EXPECT_NO_THROW(DemSimulator(TargetsOf(c), ParametersOf(c)));
    ++configs;
  }
  EXPECT_GE(configs, 3);
  const auto rock = core::LoadConfig<CalibrationConfig>(root / "rock/calibrate.toml");
  const std::vector<Parameter> p = ParametersOf(rock);
  std::vector<double> middle;
  for (const Parameter& q : p) middle.push_back(q.FromUnit(0.5));
  const Overrides v = SceneValues(p, middle);
  const auto contact = std::find_if(
      v.begin(), v.end(), [](const auto& kv) { return kv.first == "contact.normal_stiffness"; });
  ASSERT_NE(contact, v.end());
  EXPECT_NEAR(contact->second, 8e-7 * std::sqrt(1.5e13 * 2e14), 1e-6 * contact->second);
}

// J = sum w r^2 and its scatter sqrt(sum (2 w r e)^2) + sum w e^2, e = sd / sqrt(R) / u.
TEST(Calibrate, ObjectiveAndItsScatter) {
  const std::vector<Target> targets{{"a", "peak_stress_Pa", {}, 10.0, 2.0, 1.0},
                                    {"b", "peak_stress_Pa", {}, 1.0, 0.1, 2.0}};
  Evaluation e;
  e.mean = {12.0, 0.9};
  e.spread = {1.0, 0.2};
  Score(targets, 4, e);
  EXPECT_DOUBLE_EQ(e.objective, 1.0 + 2.0 * 1.0);
  const double e1 = 1.0 / 2 / 2, e2 = 0.2 / 2 / 0.1;
  EXPECT_NEAR(e.scatter,
              std::sqrt(std::pow(2 * 1 * 1.0 * e1, 2) + std::pow(2 * 2 * -1.0 * e2, 2)) + e1 * e1 +
                  2 * e2 * e2,
              1e-12);
}

// A Latin hypercube: in every dimension, one point in each of the n strata.
TEST(Calibrate, LatinHypercubeFillsEveryStratum) {
  const auto x = LatinHypercube(13, 4, core::Rng(3));
  ASSERT_EQ(x.size(), 13u);
  for (std::size_t d = 0; d < 4; ++d) {
    std::vector<int> count(13, 0);
    for (const auto& p : x) ++count[static_cast<std::size_t>(p[d] * 13)];
    for (const int c : count) EXPECT_EQ(c, 1);
  }
}

TEST(Calibrate, JournalRoundTripDropsATornLine) {
  const auto path = Scratch("journal.jsonl");
  std::filesystem::remove(path);
  const Journal j(path);
  Evaluation e;
  e.index = 4;
  e.stage = Stage::kDesign;
  e.unit = {0.25, 0.5};
  e.values = {3, 4};
  e.ok = true;
  e.mean = {1.5, std::nan("")};
  e.spread = {0.1, 0.2};
  e.objective = 2.5;
  e.scatter = 0.1;
  j.Append(e);
  std::ofstream(path, std::ios::app) << "{\"index\": 5, \"sta";  // a kill mid-write
  const std::vector<Evaluation> back = j.Load();
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].index, 4u);
  EXPECT_EQ(back[0].unit, e.unit);
  EXPECT_DOUBLE_EQ(back[0].objective, 2.5);
  EXPECT_TRUE(std::isnan(back[0].mean[1]));
  EXPECT_EQ(back[0].stage, Stage::kDesign);
}

// The stage is a closed choice: a record of a stage no search has is damaged, and skipped with a
// note like a torn one.
TEST(Calibrate, JournalSkipsAnUnknownStage) {
  const auto path = Scratch("journal_stage.jsonl");
  std::filesystem::remove(path);
  const Journal j(path);
  Evaluation e;
  e.stage = Stage::kLocal;
  e.unit = {0.5};
  e.values = {1};
  j.Append(e);
  std::string text = core::ReadInputFile(path, "journal");
  const std::size_t at = text.find("\"local\"");
  ASSERT_NE(at, std::string::npos) << text;
  std::ofstream(path, std::ios::app) << text.replace(at, 7, "\"newton\"");
  std::vector<std::string> notes;
  const std::vector<Evaluation> back = j.Load(&notes);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].stage, Stage::kLocal);
  EXPECT_EQ(notes.size(), 1u);
}

// history.h5 holds every evaluation as history.csv does, with the keys and names as columns.
TEST(Calibrate, HistoryH5RoundTrip) {
  const std::vector<Parameter> parameters{{"a", 1, 2, Scaling::kLinear},
                                          {"b.c", 1, 10, Scaling::kLog}};
  const std::vector<Target> targets{{"peak", "peak_stress_Pa", {}, 5e6, 1e5, 1}};
  std::vector<Evaluation> ev(2);
  ev[0].index = 0, ev[0].stage = Stage::kDesign, ev[0].ok = true, ev[0].values = {1.5, 3},
  ev[0].mean = {4.9e6}, ev[0].spread = {1e5};
  ev[0].objective = 1, ev[0].scatter = 0.5, ev[0].wall_time = 2;
  ev[1].index = 1, ev[1].stage = Stage::kSurrogate, ev[1].ok = false, ev[1].values = {1.2, 8},
  ev[1].mean = {std::nan("")};
  ev[1].spread = {std::nan("")}, ev[1].objective = std::nan(""), ev[1].scatter = std::nan("");
  const auto path = Scratch("history.h5");
  WriteHistoryH5(path, ev, parameters, targets);
  const core::H5Reader h5(path);
  const auto values = h5.Read<double>("/evaluations/parameters");
  EXPECT_EQ(values.dims, (std::vector<std::size_t>{2, 2}));
  EXPECT_EQ(values.data, (std::vector<double>{1.5, 3, 1.2, 8}));
  EXPECT_EQ(h5.StringAttribute("/evaluations/parameters", "columns").value_or(""), "a,b.c");
  EXPECT_EQ(h5.Read<std::uint8_t>("/evaluations/stage").data, (std::vector<std::uint8_t>{0, 1}));
  EXPECT_EQ(h5.Read<std::uint8_t>("/evaluations/ok").data, (std::vector<std::uint8_t>{1, 0}));
  EXPECT_TRUE(std::isnan(h5.Read<double>("/evaluations/objective").data[1]));
  EXPECT_EQ(h5.Read<double>("/evaluations/wall_time").units, "s");
  EXPECT_DOUBLE_EQ(h5.Read<double>("/targets/value").data[0], 5e6);
}

// A smooth model of three parameters with seed noise (1 % of each reading, the same for every
// parameter vector: common random numbers): a "peak" a sqrt(b), a "modulus" 3 b + c, a "ratio"
// c / (1 + a / 50); the targets are the model's own noise-free values at a known point.
class Model final : public Simulator {
 public:
  std::atomic<int> runs{0};
  double fail_below_a = 0;  // runs with a below this fail (a blow-up)
  std::vector<std::vector<double>> Run(const Overrides& v, int realisations,
                                       std::uint64_t seed) override {
    ++runs;
    const double a = v[0].second, b = v[1].second, c = v[2].second;
    if (a < fail_below_a)
      throw core::NumericalError("DEM energy grows (a stand-in)", core::NumericalContext{});
    std::vector<std::vector<double>> out(3);
    for (int r = 0; r < realisations; ++r) {
      core::Rng rng(seed + static_cast<std::uint64_t>(r));
      out[0].push_back(Peak(a, b) * (1 + 0.01 * rng.Normal()));
      out[1].push_back(Modulus(b, c) * (1 + 0.01 * rng.Normal()));
      out[2].push_back(Ratio(a, c) * (1 + 0.01 * rng.Normal()));
    }
    return out;
  }
  static double Peak(double a, double b) { return a * std::sqrt(b); }
  static double Modulus(double b, double c) { return 3 * b + c; }
  static double Ratio(double a, double c) { return c / (1 + a / 50); }
};

struct Case {
  std::vector<Parameter> parameters{
      {"a", 5, 100, Scaling::kLog}, {"b", 1, 9, Scaling::kLinear}, {"c", 0.5, 4, Scaling::kLinear}};
  std::vector<Target> targets;
  Case() {
    const double a = 30, b = 4, c = 2;  // the truth
    targets = {
        {"peak", "peak_stress_Pa", {}, Model::Peak(a, b), 0.02 * Model::Peak(a, b), 1},
        {"modulus", "youngs_modulus_Pa", {}, Model::Modulus(b, c), 0.02 * Model::Modulus(b, c), 1},
        {"ratio", "crack_damage_over_peak", {}, Model::Ratio(a, c), 0.02 * Model::Ratio(a, c), 1}};
  }
};

// Identifiability: the staged search recovers the known point's targets within their 2 %
// uncertainty, and the parameters within 5 % and within their reported 95 % intervals, in at
// most 60 evaluations.
TEST(Calibrate, StagedSearchRecoversKnownParameters) {
  Case k;
  Model model;
  core::NullProgress progress;
  SearchOptions o;
  o.budget = 60;
  o.realisations = 3;
  const SearchResult r = Search(k.parameters, k.targets, model, o, nullptr, progress);
  const Evaluation& best = r.evaluations[r.best];
  std::printf("staged: %zu evaluations, best J = %.3g (scatter %.3g) at %zu, stopped by %s\n",
              r.evaluations.size(), best.objective, best.scatter, r.best, r.stopped_by.c_str());
  EXPECT_LE(r.evaluations.size(), 60u);
  EXPECT_EQ(model.runs.load(), static_cast<int>(r.evaluations.size()));
  for (std::size_t t = 0; t < 3; ++t)
    EXPECT_NEAR(best.mean[t], k.targets[t].value, k.targets[t].uncertainty) << k.targets[t].name;
  EXPECT_NEAR(best.values[0] / 30, 1, 0.05);
  EXPECT_NEAR(best.values[1] / 4, 1, 0.05);
  EXPECT_NEAR(best.values[2] / 2, 1, 0.05);
  EXPECT_EQ(r.evaluations[0].stage, Stage::kDesign);
  EXPECT_NE(r.evaluations.back().stage, Stage::kDesign);
  // The truth lies within the reported 95 % intervals.
  ASSERT_TRUE(r.uncertainty.has_value());
  const double truth[3] = {30, 4, 2};
  for (std::size_t q = 0; q < 3; ++q) {
    EXPECT_LE(r.uncertainty->low[q], truth[q]) << q;
    EXPECT_GE(r.uncertainty->high[q], truth[q]) << q;
  }
}

// One realisation leaves J no scatter to stop at: the search stops once its best point has every
// target within its uncertainty (the measurement cannot tell a better one), sooner than a search
// told to go on to its patience or budget.
TEST(Calibrate, StagedSearchStopsWithinTheUncertainties) {
  Case k;
  core::NullProgress progress;
  SearchOptions o;
  o.budget = 60;
  o.realisations = 1;
  Model model;
  const SearchResult r = Search(k.parameters, k.targets, model, o, nullptr, progress);
  EXPECT_EQ(r.stopped_by, "converged (every target within its uncertainty)");
  const Evaluation& best = r.evaluations[r.best];
  for (std::size_t t = 0; t < 3; ++t)
    EXPECT_LE(std::abs(best.mean[t] - k.targets[t].value), k.targets[t].uncertainty) << t;
  o.stop_within_uncertainty = false;
  Model on;
  const SearchResult longer = Search(k.parameters, k.targets, on, o, nullptr, progress);
  EXPECT_NE(longer.stopped_by, r.stopped_by);
  EXPECT_GT(longer.evaluations.size(), r.evaluations.size());
}

// A run that fails is recorded with its reason and the search goes on.
TEST(Calibrate, FailedRunsAreKeptAndSkipped) {
  Case k;
  Model model;
  model.fail_below_a = 12;  // part of the design fails
  core::NullProgress progress;
  SearchOptions o;
  o.budget = 40;
  const SearchResult r = Search(k.parameters, k.targets, model, o, nullptr, progress);
  int failed = 0;
  for (const Evaluation& e : r.evaluations) {
    if (!e.ok) {
      ++failed;
      EXPECT_NE(e.failure.find("energy grows"), std::string::npos);
    }
  }
  EXPECT_GT(failed, 0);
  EXPECT_TRUE(r.evaluations[r.best].ok);
  EXPECT_NEAR(r.evaluations[r.best].values[0] / 30, 1, 0.1);
  // Every run failing is an error that says so.
  model.fail_below_a = 1e9;
  EXPECT_THROW(Search(k.parameters, k.targets, model, o, nullptr, progress), core::RuntimeFailure);
}

// Resume: a calibration stopped after 8 evaluations (its journal holds them) and resumed with
// the full budget ends at the same best point as an uninterrupted one, runs only those it had
// not run, and lists the same evaluations.
TEST(Calibrate, ResumeEndsWhereAnUninterruptedRunEnds) {
  Case k;
  core::NullProgress progress;
  SearchOptions o;
  o.budget = 60;
  Model whole;
  const SearchResult full = Search(k.parameters, k.targets, whole, o, nullptr, progress);
  const auto path = Scratch("resume.jsonl");
  std::filesystem::remove(path);
  const Journal journal(path);
  Model first, second;
  SearchOptions cut = o;
  cut.budget = 8;
  Search(k.parameters, k.targets, first, cut, &journal, progress);
  ASSERT_EQ(journal.Load().size(), 8u);
  const SearchResult resumed = Search(k.parameters, k.targets, second, o, &journal, progress);
  EXPECT_GT(full.evaluations.size(), 9u);
  EXPECT_EQ(resumed.reused, 8u);
  EXPECT_EQ(second.runs.load(), static_cast<int>(full.evaluations.size()) - 8);
  ASSERT_EQ(resumed.evaluations.size(), full.evaluations.size());
  for (std::size_t q = 0; q < full.evaluations.size(); ++q)
    EXPECT_EQ(resumed.evaluations[q].unit, full.evaluations[q].unit);
  EXPECT_EQ(resumed.best, full.best);
  EXPECT_EQ(resumed.evaluations[resumed.best].values, full.evaluations[full.best].values);
  EXPECT_EQ(journal.Load().size(), full.evaluations.size());
}

// The DEM behind the interface: a run past its time limit fails saying so (the search then keeps
// it as a failed evaluation), and a key the scene does not know is refused before any run.
TEST(Calibrate, DemRunsStopAtTheirTimeLimit) {
  const std::filesystem::path scene =
      std::filesystem::path(ROCKLAB_SOURCE_DIR) / "data_synthetic/calibrate/bdt/scene.toml";
  const std::vector<Parameter> parameters{{"grains.cement_factor", 0.2, 1.0, Scaling::kLinear}};
  const std::vector<Target> targets{{"peak", "peak_stress_Pa", scene, 6e6, 1e6, 1}};
  DemRunOptions limited;
  limited.time_limit = 1e-3;
  DemSimulator quick(targets, parameters, limited);
  try {
    quick.Run({{"grains.cement_factor", 0.5}}, 1, 7);
    ADD_FAILURE() << "no time limit";
  } catch (const core::RuntimeFailure& e) {
    EXPECT_NE(std::string(e.what()).find("time limit"), std::string::npos) << e.what();
  }
  const std::vector<Parameter> typo{{"grains.cement_facter", 0.2, 1.0, Scaling::kLinear}};
  EXPECT_THROW(DemSimulator(targets, typo), core::InputError);
}

// Runs in child processes (the default of `rocklab calibrate`) give the very readings of runs in
// this process: the child is the same DEM, and its readings cross as 17-digit JSON.
TEST(Calibrate, ChildRunsGiveTheInProcessReadings) {
  const std::filesystem::path scene =
      std::filesystem::path(ROCKLAB_SOURCE_DIR) / "data_synthetic/calibrate/bdt/scene.toml";
  const std::vector<Parameter> parameters{{"grains.cement_factor", 0.2, 1.0, Scaling::kLinear}};
  const std::vector<Target> targets{{"peak", "peak_stress_Pa", scene, 6e6, 1e6, 1},
                                    {"cd", "crack_damage_stress_Pa", scene, 4e6, 1e6, 1}};
  DemSimulator here(targets, parameters);
  DemRunOptions isolated;
  isolated.worker = {ROCKLAB_EXE, "calibrate-worker"};
  DemSimulator child(targets, parameters, isolated);
  const Overrides values{{"grains.cement_factor", 0.6}};
  const auto a = here.Run(values, 2, 7);
  const auto b = child.Run(values, 2, 7);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a, b);
  EXPECT_GT(a[0][0], 1e6);
}

// What a worker's end means for its run: death by a signal, an error it replied, an exit without
// readings and a hang past the time limit (killed) each fail the run saying which. The scripts
// stand in for workers: they read the request line on stdin and reply (or not) on stdout.
TEST(Calibrate, AWorkersEndIsItsRunsFailure) {
  const std::filesystem::path scene =
      std::filesystem::path(ROCKLAB_SOURCE_DIR) / "data_synthetic/calibrate/bdt/scene.toml";
  const std::vector<Parameter> parameters{{"grains.cement_factor", 0.2, 1.0, Scaling::kLinear}};
  const std::vector<Target> targets{{"peak", "peak_stress_Pa", scene, 6e6, 1e6, 1}};
  const auto failure = [&](const std::string& script, double time_limit) {
    DemRunOptions o;
    o.time_limit = time_limit;
    o.worker = {"/bin/sh", "-c", "read -r line; " + script, "sh"};
    DemSimulator sim(targets, parameters, o);
    try {
      sim.Run({{"grains.cement_factor", 0.5}}, 1, 7);
    } catch (const core::RuntimeFailure& e) {
      return std::string(e.what());
    }
    return std::string("no failure");
  };
  const std::string crash = failure("echo 'about to fall' >&2; kill -SEGV $$", 0);
  EXPECT_NE(crash.find("signal 11 (Segmentation fault)"), std::string::npos) << crash;
  EXPECT_NE(crash.find("about to fall"), std::string::npos) << crash;
  EXPECT_NE(crash.find("seed 7"), std::string::npos) << crash;
  EXPECT_EQ(failure("echo '{\"error\": \"energy grows at step 12\"}'", 0),
            "energy grows at step 12 (seed 7)");
  EXPECT_NE(failure("exit 3", 0).find("exited with status 3 without its readings"),
            std::string::npos);
  EXPECT_NE(failure("echo 'hello'", 0).find("something else than readings"), std::string::npos);
  const std::string hang = failure("exec sleep 30", 0.05);
  EXPECT_NE(hang.find("was killed"), std::string::npos) << hang;
  // A line that is not a request is bad input for the worker; a run that fails is its reply.
  std::istringstream bad("{\"scene\": 3}\n");
  EXPECT_THROW(ServeDemRuns(bad, [](const std::string&) {}), core::InputError);
  std::istringstream unknown(nlohmann::json{{"scene", scene.string()},
                                            {"text", "[bond]\ntensile_strenght = 1\n"},
                                            {"seed", 1},
                                            {"threads", 1},
                                            {"time_limit_s", 0}}
                                 .dump() +
                             "\n");
  std::string reply;
  ServeDemRuns(unknown, [&reply](const std::string& line) { reply += line; });
  EXPECT_NE(reply.find("\"error\""), std::string::npos) << reply;
  EXPECT_NE(reply.find("tensile_strenght"), std::string::npos) << reply;
}

// A calibration whose DEM worker crashes now and then goes on: the crashed evaluations are kept
// as failed with the signal as their reason, the others are the real DEM's. The stand-in worker
// passes each request to a real one and dies by SIGSEGV at its second request, so with one
// thread evaluations 1 and 3 crash (a new worker serves each after a crash).
TEST(Calibrate, CrashedRunsDoNotStopTheCalibration) {
  const std::filesystem::path scene =
      std::filesystem::path(ROCKLAB_SOURCE_DIR) / "data_synthetic/calibrate/bdt/scene.toml";
  const std::vector<Parameter> parameters{{"grains.cement_factor", 0.2, 1.0, Scaling::kLinear}};
  const std::vector<Target> targets{{"peak", "peak_stress_Pa", scene, 6.857e6, 0.455e6, 1}};
  const std::string script = fmt::format(
      "n=0; while IFS= read -r line; do n=$((n + 1)); if [ $n -eq 2 ]; then kill -SEGV $$; fi; "
      "printf '%s\\n' \"$line\" | {} calibrate-worker; done",
      ROCKLAB_EXE);
  DemRunOptions crashing;
  crashing.worker = {"/bin/sh", "-c", script, "sh"};
  DemSimulator sim(targets, parameters, crashing);
  core::NullProgress progress;
  SearchOptions o;
  o.budget = 5;
  o.design_points = 5;
  o.threads = 1;
  o.realisations = 1;
  o.seed = 7;
  const SearchResult r = Search(parameters, targets, sim, o, nullptr, progress);
  ASSERT_EQ(r.evaluations.size(), 5u);
  for (const Evaluation& e : r.evaluations) {
    const bool crashed = e.index == 1 || e.index == 3;
    EXPECT_EQ(e.ok, !crashed) << e.index << ": " << e.failure;
    if (crashed) {
      EXPECT_NE(e.failure.find("signal 11"), std::string::npos) << e.failure;
    } else {
      EXPECT_GT(e.mean[0], 1e6);
    }
  }
  EXPECT_TRUE(r.evaluations[r.best].ok);
}

// A dynamic target (issue 9): a calibration names the virtual Split-Hopkinson scene like any
// other, so a peak measured in the bars is matched by a simulated test at the same striker
// velocity, reduced from its gauges as the lab's is. Here the disc of data_synthetic/dem/shpb_bdt
// (3.5 m/s, a 170 /s plateau) at its own grains' strength scale of 10 MPa gives the reading; a
// search over 5-20 MPa finds that scale again within 10 %. The bars read the disc's peak with
// its inertia: half the strength reads some 20 % less (7 MPa about 9 % less, within a
// realisation's spread).
TEST(Calibrate, DynamicTargetsNameTheVirtualBar) {
  const std::filesystem::path scene =
      std::filesystem::path(ROCKLAB_SOURCE_DIR) / "data_synthetic/dem/shpb_bdt/scene.toml";
  const std::vector<Parameter> parameters{
      {"weibull.tensile_strength.scale", 5e6, 20e6, Scaling::kLog}};
  std::vector<Target> targets{{"dynamic peak", "peak_stress_Pa", scene, 0, 1, 1}};
  DemSimulator truth(targets, parameters);
  const double measured = truth.Run({{"weibull.tensile_strength.scale", 10e6}}, 1, 7)[0][0];
  const double weaker = truth.Run({{"weibull.tensile_strength.scale", 5e6}}, 1, 7)[0][0];
  EXPECT_LT(weaker, 0.9 * measured);
  targets[0].value = measured;
  targets[0].uncertainty = 0.02 * measured;
  DemSimulator sim(targets, parameters);
  core::NullProgress progress;
  SearchOptions o;
  o.budget = 12;
  o.realisations = 1;
  o.seed = 7;
  const SearchResult r = Search(parameters, targets, sim, o, nullptr, progress);
  const Evaluation& best = r.evaluations[r.best];
  EXPECT_NEAR(best.values[0] / 10e6, 1.0, 0.1);
  EXPECT_NEAR(best.mean[0] / measured, 1.0, 0.04);
}

}  // namespace
}  // namespace rocklab::calibrate
