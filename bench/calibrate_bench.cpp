// The calibration benchmark (issue 7): a 6-parameter calibration of the grain rock to the peak
// and crack-damage stresses of a Brazilian disc and a compression cylinder
// (data_synthetic/calibrate/bench), the staged search against plain NLopt BOBYQA and CRS2 from
// the same start, 60 evaluations each, 2 realisations an evaluation.
//
// The targets are the model's own readings at known values (the means over seeds 7-10, so that
// no calibration's two seeds reproduce them exactly), their uncertainty the model's own scatter
// there (the standard deviation over those seeds). A strategy has reached the targets' scatter at
// the first evaluation whose every reading lies within one uncertainty of its target; the table
// gives that evaluation, the DEM runs and the wall time it took, and where each strategy ended.
// A plain program (no Google Benchmark): `./build/release/bench/calibrate_bench [DATA_DIR]`.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "calibrate/dem_simulator.hpp"
#include "calibrate/strategy.hpp"
#include "core/progress.hpp"

namespace {

using namespace rocklab::calibrate;
using Clock = std::chrono::steady_clock;

// The DEM simulator, with the time each evaluation finished.
class Timed final : public Simulator {
 public:
  Timed(DemSimulator& inner, Clock::time_point start) : inner_(inner), start_(start) {}
  std::vector<std::vector<double>> Run(const Overrides& values, int realisations,
                                       std::uint64_t seed) override {
    auto out = inner_.Run(values, realisations, seed);
    const std::lock_guard<std::mutex> lock(mutex_);
    std::vector<double> key;
    for (const auto& v : values) key.push_back(v.second);
    finished_[key] = std::chrono::duration<double>(Clock::now() - start_).count();
    return out;
  }
  double FinishedAt(const std::vector<double>& values) const {
    const auto it = finished_.find(values);
    return it == finished_.end() ? std::nan("") : it->second;
  }

 private:
  DemSimulator& inner_;
  Clock::time_point start_;
  std::mutex mutex_;
  std::map<std::vector<double>, double> finished_;
};

// The readings at the truth over seeds 7-10 become the targets' values and uncertainties.
void TargetsAtTruth(const std::vector<Parameter>& parameters, const std::vector<double>& truth,
                    std::vector<Target>& targets) {
  DemSimulator sim(targets, parameters);
  Overrides at;
  for (std::size_t k = 0; k < parameters.size(); ++k) at.emplace_back(parameters[k].key, truth[k]);
  const auto runs = sim.Run(at, 4, 7);
  for (std::size_t t = 0; t < targets.size(); ++t) {
    double mean = 0, sq = 0;
    for (const double v : runs[t]) mean += v;
    mean /= 4;
    for (const double v : runs[t]) sq += (v - mean) * (v - mean);
    targets[t].value = mean;
    targets[t].uncertainty = std::sqrt(sq / 3);
    std::printf("target %s: %.4g +- %.3g\n", targets[t].name.c_str(), mean, targets[t].uncertainty);
  }
}

// The first evaluation with every target within its uncertainty, or -1.
long FirstWithin(const SearchResult& r, const std::vector<Target>& targets) {
  for (const Evaluation& e : r.evaluations) {
    if (!e.ok) continue;
    bool within = true;
    for (std::size_t t = 0; t < targets.size(); ++t)
      within = within && std::abs(e.mean[t] - targets[t].value) <= targets[t].uncertainty;
    if (within) return static_cast<long>(e.index);
  }
  return -1;
}

// One strategy's row of the table.
void RunStrategy(const char* name, Strategy strategy, const std::vector<Parameter>& parameters,
                 const std::vector<Target>& targets) {
  DemSimulator dem(targets, parameters);
  const Clock::time_point start = Clock::now();
  Timed timed(dem, start);
  SearchOptions o;
  o.strategy = strategy;
  o.budget = 60;
  o.realisations = 2;
  o.seed = 7;
  o.threads = 2;
  rocklab::core::NullProgress progress;
  const SearchResult r = Search(parameters, targets, timed, o, nullptr, progress);
  const long reached = FirstWithin(r, targets);
  const Evaluation& best = r.evaluations[r.best];
  std::string misfits;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    misfits +=
        (t ? ", " : "") +
        std::to_string((best.mean[t] - targets[t].value) / targets[t].uncertainty).substr(0, 5);
  }
  if (reached >= 0) {
    const Evaluation& e = r.evaluations[static_cast<std::size_t>(reached)];
    std::printf("| %s | %ld | %ld | %.0f | %zu | %s | %.3g | %s |\n", name, reached + 1,
                (reached + 1) * 2 * 2, timed.FinishedAt(e.values), r.evaluations.size(),
                r.stopped_by.c_str(), best.objective, misfits.c_str());
  } else {
    std::printf("| %s | not reached | - | - | %zu | %s | %.3g | %s |\n", name, r.evaluations.size(),
                r.stopped_by.c_str(), best.objective, misfits.c_str());
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path data =
      argc > 1 ? argv[1]
               : std::filesystem::path(ROCKLAB_SOURCE_DIR) / "data_synthetic/calibrate/bench";
  // Bounds that put the truth off the cube's centre (at 0.22-0.38 of each range), where the
  // plain local searches start.
  const std::vector<Parameter> parameters{
      {"weibull.tensile_strength.scale", 5e6, 40e6, Scaling::kLog},
      {"weibull.shear_strength.scale", 10e6, 100e6, Scaling::kLog},
      {"grains.cement_factor", 0.2, 1.0, Scaling::kLinear},
      {"weibull.normal_stiffness.scale", 1e13, 3e14, Scaling::kLog},
      {"weibull.tensile_strength.shape", 2, 40, Scaling::kLog},
      {"contact.friction", 0.3, 1.2, Scaling::kLinear}};
  const std::vector<double> truth{10e6, 20e6, 0.5, 3e13, 5, 0.5};
  std::vector<Target> targets;
  for (const char* scene : {"bdt.toml", "uct.toml"}) {
    for (const char* field : {"peak_stress_Pa", "crack_damage_stress_Pa"}) {
      targets.push_back({std::string(scene) + ":" + field, field, data / scene, 0, 1, 1});
    }
  }
  TargetsAtTruth(parameters, truth, targets);
  std::printf(
      "\n| strategy | evaluations to the targets' scatter | DEM runs | wall s | evaluations run | "
      "stopped by | best J | misfits at the best (in uncertainties) |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  RunStrategy("staged", Strategy::kStaged, parameters, targets);
  RunStrategy("bobyqa", Strategy::kBobyqa, parameters, targets);
  RunStrategy("crs2", Strategy::kCrs2, parameters, targets);
  return 0;
}
