// Studies over realisations: the same scene with N seeds (the grains, and a random packing, drawn
// anew), run in parallel, and the statistics users read off them.
//
// FitWeibull fits the two-parameter Weibull law (4.7) to strengths x_1..x_n by maximum likelihood
// (Ceres' gradient solver on log m, log eta0; the log-likelihood
//   l(m, eta0) = n ln m - n m ln eta0 + (m - 1) sum ln x - sum (x / eta0)^m),
// with the confidence interval of m from the profile likelihood: eta0 has the closed form
// eta0(m)^m = sum x^m / n, and the interval is where 2 (l_max - l_p(m)) stays below the chi-square
// (1 degree of freedom) quantile of the confidence (3.84 at 95 %). The MLE of m is biased high for
// few samples (measured, 2,000 samples each: +17 % at n = 10, +7 % at 20, +5 % at 30, +3 % at 50);
// the interval holds the true m at its confidence all the same (tests/dem/study_test.cpp).
//
// Per realisation, besides the scene's summary:
//   crack start (bdt): where the first macro crack's first break was, s = |y| / R along the
//     loading axis: "contact" for s >= 2/3, "centre" for s <= 1/3, else "between";
//   tortuosity of the main crack (the largest cluster of broken bonds joined through shared
//     particles at the end): its breaks binned along y in bins of 2 mean particle diameters, the
//     polyline through each bin's mean x, its length over the distance between its ends (1 for a
//     straight crack; NaN for a crack of fewer than 3 bins).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/progress.hpp"
#include "dem/config.hpp"
#include "dem/scene.hpp"

namespace rocklab::dem {

struct WeibullFit {
  double modulus = 0;                        // m
  double scale = 0;                          // eta0
  double modulus_low = 0, modulus_high = 0;  // the profile-likelihood interval of m
  double confidence = 0.95;
  std::size_t samples = 0;
};

// At least 3 positive finite values (else an InputError saying which).
WeibullFit FitWeibull(const std::vector<double>& x, double confidence = 0.95);

// The profile log-likelihood l_p(m) (eta0 at its optimum for m).
double WeibullProfileLogLikelihood(const std::vector<double>& x, double m);

// Where a disc's first macro crack started: under a loading contact, between, or in the central
// third (a valid indirect tensile test); none without a macro crack.
enum class CrackStart { kNone, kContact, kBetween, kCentre };
}  // namespace rocklab::dem

template <>
struct rocklab::core::EnumNames<rocklab::dem::CrackStart> {
  static constexpr std::array<std::pair<rocklab::dem::CrackStart, std::string_view>, 4> kValues{
      {{rocklab::dem::CrackStart::kNone, "none"},
       {rocklab::dem::CrackStart::kContact, "contact"},
       {rocklab::dem::CrackStart::kBetween, "between"},
       {rocklab::dem::CrackStart::kCentre, "centre"}}};
};

namespace rocklab::dem {

struct CrackPath {
  double tortuosity = std::numeric_limits<double>::quiet_NaN();
  std::size_t breaks = 0;  // in the main crack
};

CrackStart ClassifyCrackStart(const std::optional<Vec3>& origin, double disc_radius);
// The main crack of `breaks` among `particles` spheres of mean diameter `diameter`.
CrackPath MainCrack(const std::vector<BreakEvent>& breaks, std::size_t particles, double diameter);

struct Realisation {
  std::uint64_t seed = 0;
  bool ok = false;
  std::string failure;  // why the run failed
  SceneResult result;
  CrackStart start = CrackStart::kNone;
  CrackPath crack;
  std::size_t broken_cement = 0, broken_grain = 0;
  double wall_time = 0;  // s
  // The last state, for the crack-path pictures: centres, radii, each particle's lost bonds.
  std::vector<Vec3> positions;
  std::vector<double> radii, damage;
};

// Runs `count` realisations of `config`, seeds config.specimen.seed + k, `threads` at a time
// (0: the machine's; each run on one thread when there are several runs, else on all). A run that
// throws is kept as failed with its reason; progress counts finished runs.
std::vector<Realisation> RunStudy(const SceneConfig& config, int count, int threads,
                                  core::Progress& progress);

}  // namespace rocklab::dem
