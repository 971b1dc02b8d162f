// A calibration with and without its packings reused (issue 24): the random-packed disc of
// data_synthetic/dem/bdt_random (785 spheres after bonding) calibrated in this process
// (DemSimulator without workers) on two bond keys to a peak and a crack-damage stress, 3
// realisations an evaluation, one evaluation at a time. "Reused" is the library as it
// is (each seed packed once, dem/packing_cache.hpp); "fresh" empties the packing cache before
// every run, as every run packed before. The two searches must end at the same point to the
// bit (a reused packing is the fresh one); the table gives wall and CPU seconds per evaluation.
// A plain program: `build/release/bench/calibrate_reuse [EVALUATIONS]` (default 12).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench/process_cpu.hpp"
#include "calibrate/dem_simulator.hpp"
#include "calibrate/strategy.hpp"
#include "core/progress.hpp"
#include "dem/packing_cache.hpp"

namespace {

using namespace rocklab::calibrate;

// The DEM simulator with the packing cache emptied before each run.
class Fresh final : public Simulator {
 public:
  explicit Fresh(Simulator& inner) : inner_(inner) {}
  std::vector<std::vector<double>> Run(const Overrides& values, int realisations,
                                       std::uint64_t seed) override {
    std::vector<std::vector<double>> out;
    for (int k = 0; k < realisations; ++k) {  // one seed at a time, each packed anew
      rocklab::dem::ClearPackingCache();
      const auto one = inner_.Run(values, 1, seed + static_cast<std::uint64_t>(k));
      out.resize(one.size());
      for (std::size_t t = 0; t < one.size(); ++t) out[t].push_back(one[t][0]);
    }
    return out;
  }

 private:
  Simulator& inner_;
};

using rocklab::bench::ProcessCpu;

struct Outcome {
  SearchResult search;
  double wall = 0, cpu = 0;
};

Outcome Calibrate(Simulator& simulator, const std::vector<Parameter>& parameters,
                  const std::vector<Target>& targets, int budget) {
  SearchOptions o;
  o.budget = budget;
  o.realisations = 3;
  o.threads = 1;
  o.stop_within_uncertainty = false;  // the same number of evaluations both ways
  rocklab::core::NullProgress progress;
  const auto w0 = std::chrono::steady_clock::now();
  const double c0 = ProcessCpu();
  Outcome out{Search(parameters, targets, simulator, o, nullptr, progress), 0, 0};
  out.cpu = ProcessCpu() - c0;
  out.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int budget = argc > 1 ? std::atoi(argv[1]) : 12;
  const std::string scene =
      std::string(ROCKLAB_SOURCE_DIR) + "/data_synthetic/dem/bdt_random/scene.toml";
  const std::vector<Parameter> parameters{
      {"bond.tensile_strength", 4e6, 25e6, Scaling::kLog},
      {"bond.shear_strength", 1, 4, Scaling::kLog, "bond.tensile_strength"}};
  // The scene's own readings at its shipped strengths are about 1.8 MPa (peak); the targets
  // are a little off them, so that the search has to move.
  const std::vector<Target> targets{
      {"peak", "peak_stress_Pa", scene, 2.2e6, 0.1e6},
      {"crack damage", "crack_damage_stress_Pa", scene, 1.6e6, 0.2e6}};
  DemSimulator dem(targets, parameters);
  const Outcome reused = Calibrate(dem, parameters, targets, budget);
  const auto packed_reused = rocklab::dem::PackingCacheStats().packed;
  Fresh fresh_sim(dem);
  const Outcome fresh = Calibrate(fresh_sim, parameters, targets, budget);
  const auto& a = reused.search.evaluations[reused.search.best];
  const auto& b = fresh.search.evaluations[fresh.search.best];
  const bool same = a.values == b.values && a.mean == b.mean;
  const double n = static_cast<double>(reused.search.evaluations.size());
  std::printf(
      "| packings | evaluations | DEM runs | packed | wall s an evaluation | CPU s an "
      "evaluation |\n|---|---|---|---|---|---|\n");
  std::printf("| reused | %zu | %zu | %zu | %.3f | %.3f |\n", reused.search.evaluations.size(),
              reused.search.evaluations.size() * 3, packed_reused, reused.wall / n, reused.cpu / n);
  std::printf("| fresh | %zu | %zu | %zu | %.3f | %.3f |\n", fresh.search.evaluations.size(),
              fresh.search.evaluations.size() * 3, fresh.search.evaluations.size() * 3,
              fresh.wall / n, fresh.cpu / n);
  std::printf(
      "fresh / reused: %.2f x the wall time, %.2f x the CPU; the same best point to the "
      "bit: %s\n",
      fresh.wall / reused.wall, fresh.cpu / reused.cpu, same ? "yes" : "NO");
  return same ? 0 : 1;
}
