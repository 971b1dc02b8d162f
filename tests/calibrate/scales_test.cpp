// The staged search's moves along proportional parameters (Parameter::scales), against a
// rock-like model whose readings are proportional to a strength and a stiffness by construction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "calibrate/config.hpp"
#include "calibrate/problem.hpp"
#include "calibrate/strategy.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"

namespace rocklab::calibrate {
namespace {

// Parameters as the DEM's rock calibration has them: a stiffness kn, the ratio ks / kn, a
// strength s and the ratio c / s. The readings: UCS = s g, BTS = s h, E = kn q, nu = p, with g,
// h, q, p functions of the two ratios alone, so UCS and BTS are exactly proportional to s and E
// to kn. A 3 % ripple in the ratios stands for the seed's rough response (a crack path that
// changes with them) which a quadratic surrogate cannot follow. Coupled, as the flat-joint DEM
// is (measured on data_synthetic/dem/rock/uct.toml: c / sigma_c 30 -> 15 moved nu 0.24 -> 0.10
// and E 46 -> 50 GPa at the same stiffnesses), nu and E depend on both ratios; its four targets
// are met near ks / kn 1.4, c / s 51 (a grid search of the formulas; the strain term below is 1
// there).
class RockModel final : public Simulator {
 public:
  explicit RockModel(bool coupled = false) : coupled_(coupled) {}
  std::vector<std::vector<double>> Run(const Overrides& v, int realisations,
                                       std::uint64_t) override {
    const double kn = v[0].second, ks = v[1].second / kn, s = v[2].second, c = v[3].second / s;
    const double ripple = 1 + 0.03 * std::sin(23 * std::log(c)) * std::cos(19 * std::log(ks));
    const double ucs = s * (2.2 + 0.45 * c) * std::pow(ks, 0.2) * ripple;
    const double bts = s * 0.9 * std::pow(c, 0.15) / ripple;
    const double e = kn * 6e-4 * std::pow(ks, 0.3) * (coupled_ ? std::pow(20 / c, 0.2) : 1.0);
    // Coupled, nu also grows with the strain at the peak (UCS / E; 1 at the targets'), which a
    // move of s or kn changes: the moves are then proportional only nearly.
    const double strain = coupled_ ? std::pow(ucs / e / (200.0 / 60e3), 0.15) : 1.0;
    const double nu = 0.45 / (1 + ks) * (coupled_ ? std::pow(c / 20, 0.3) * strain : 1.0);
    const auto n = static_cast<std::size_t>(realisations);
    return {std::vector<double>(n, ucs), std::vector<double>(n, bts), std::vector<double>(n, e),
            std::vector<double>(n, nu)};
  }

 private:
  bool coupled_;
};

struct RockCase {
  std::vector<Parameter> parameters{{"kn", 1.5e13, 2e14, Scaling::kLog, "", {"E"}},
                                    {"ks", 0.4, 4, Scaling::kLog, "kn"},
                                    {"s", 3e6, 40e6, Scaling::kLog, "", {"UCS", "BTS"}},
                                    {"c", 3, 100, Scaling::kLog, "s"}};
  std::vector<Target> targets{{"UCS", "UCS", {}, 200e6, 10e6},
                              {"BTS", "BTS", {}, 12e6, 1e6},
                              {"E", "E", {}, 60e9, 3e9},
                              {"nu", "nu", {}, 0.25, 0.03}};
};

SearchResult Calibrate(const RockCase& k, std::uint64_t seed = 1, bool coupled = false) {
  core::NullProgress progress;
  SearchOptions o;
  o.budget = 60;
  o.realisations = 1;
  o.threads = 2;
  o.seed = seed;
  RockModel model(coupled);
  return Search(k.parameters, k.targets, model, o, nullptr, progress);
}

// A move sets E to its target exactly (the stiffness scales E alone, f = v / r: the formula with
// one target), and puts UCS and BTS at the least-squares factor of the two: so after a move the
// ratio UCS / BTS of the point it came from is kept.
TEST(Scales, AMoveHitsASingleScaledTargetExactly) {
  const SearchResult r = Calibrate(RockCase{});
  int moves = 0;
  for (const Evaluation& e : r.evaluations) {
    if (e.stage != Stage::kScaled) continue;
    ++moves;
    const bool clamped = e.values[0] <= 1.5e13 * (1 + 1e-12) || e.values[0] >= 2e14 * (1 - 1e-12);
    if (!clamped) {
      EXPECT_NEAR(e.mean[2] / 60e9, 1, 1e-9) << e.index;
    }
  }
  EXPECT_GT(moves, 0);
}

// Over twelve designs (seeds), the search with the moves meets all four targets within their
// uncertainty every time, in fewer evaluations than the same search without them, whose surrogate
// and BOBYQA steps must find the two scales as well (measured: 148 against 292, two of the plain
// searches at the budget of 60).
TEST(Scales, TheMovesReachEveryTargetSooner) {
  std::size_t with_moves = 0, without_moves = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    RockCase with, without;
    for (Parameter& p : without.parameters) p.scales.clear();
    const SearchResult r = Calibrate(with, seed);
    EXPECT_EQ(r.stopped_by, "converged (every target within its uncertainty)") << seed;
    const Evaluation& best = r.evaluations[r.best];
    for (std::size_t t = 0; t < 4; ++t)
      EXPECT_LE(std::abs(best.mean[t] - with.targets[t].value), with.targets[t].uncertainty) << t;
    with_moves += r.evaluations.size();
    without_moves += Calibrate(without, seed).evaluations.size();
  }
  std::printf("evaluations over 12 designs: %zu with the moves, %zu without\n", with_moves,
              without_moves);
  EXPECT_LT(static_cast<double>(with_moves), 0.75 * static_cast<double>(without_moves));
}

// The coupled model: every one of twelve designs meets the four targets within the budget of 60
// (measured: 167 evaluations in all, at most 18 a design; 197 and 24 with the trust region in
// the whole cube).
TEST(Scales, TheCoupledModelIsMetWithinTheBudget) {
  std::size_t total = 0, most = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const RockCase k;
    const SearchResult r = Calibrate(k, seed, true);
    EXPECT_EQ(r.stopped_by, "converged (every target within its uncertainty)") << seed;
    const Evaluation& best = r.evaluations[r.best];
    for (std::size_t t = 0; t < 4; ++t)
      EXPECT_LE(std::abs(best.mean[t] - k.targets[t].value), k.targets[t].uncertainty) << t;
    total += r.evaluations.size();
    most = std::max(most, r.evaluations.size());
  }
  std::printf("coupled model, evaluations over 12 designs: %zu, at most %zu\n", total, most);
}

CalibrationConfig Parse(const std::string& text) {
  return core::ParseConfig<CalibrationConfig>(
      core::ConfigDocument::Parse(text, "calibrate.toml", "/cfg"));
}

// The config names targets by their names; an unknown one, a target in two parameters' scales
// or scales on a key relative to another is refused, saying which.
TEST(Scales, ConfigChecksTheNames) {
  const std::string targets =
      "[[target]]\nname = \"UCS\"\nscene = \"s.toml\"\nfield = \"peak_stress_Pa\"\nvalue = 1\n"
      "uncertainty = 1\n[[target]]\nscene = \"d.toml\"\nfield = \"peak_stress_Pa\"\nvalue = 1\n"
      "uncertainty = 1\n";
  const std::string s =
      "[[parameter]]\nkey = \"bond.tensile_strength\"\nmin = 1\nmax = 2\n"
      "scales = [\"UCS\", \"d:peak_stress_Pa\"]\n";
  EXPECT_EQ(Parse(s + targets).parameter[0].scales.size(), 2u);
  const auto refused = [&](const std::string& text, const std::string& what) {
    try {
      Parse(text);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused("[[parameter]]\nkey = \"a\"\nmin = 1\nmax = 2\nscales = [\"BTS\"]\n" + targets,
          "scales names no target \"BTS\"");
  refused(s + "[[parameter]]\nkey = \"b\"\nmin = 1\nmax = 2\nscales = [\"UCS\"]\n" + targets,
          "target \"UCS\" is scaled by two parameters");
  refused(s +
              "[[parameter]]\nkey = \"b\"\nmin = 1\nmax = 2\nrelative_to = "
              "\"bond.tensile_strength\"\nscales = [\"x\"]\n" +
              targets,
          "scales on a key relative to another");
}

}  // namespace
}  // namespace rocklab::calibrate
