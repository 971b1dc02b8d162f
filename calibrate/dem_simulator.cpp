#include "calibrate/dem_simulator.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "dem/config.hpp"
#include "dem/scene.hpp"

namespace rocklab::calibrate {

namespace {

dem::SceneConfig ParseScene(const std::filesystem::path& scene, const std::string& text) {
  const std::filesystem::path dir = scene.parent_path().empty() ? std::filesystem::path(".") : scene.parent_path();
  return core::ParseConfig<dem::SceneConfig>(core::ConfigDocument::Parse(text, scene.string() + " (with the calibrated keys)", dir));
}

dem::SceneConfig ReadScene(const std::filesystem::path& scene, const Overrides& values) {
  return ParseScene(scene, OverrideScene(scene, values));
}

}  // namespace

std::string CalibratedScene(const std::filesystem::path& scene, const Overrides& values) {
  std::string text = OverrideScene(scene, values);
  ParseScene(scene, text);
  return text;
}

namespace {

// Progress that stops a run past its wall-time limit (the scene reports at every history row).
class Deadline final : public core::Progress {
 public:
  explicit Deadline(double limit) : limit_(limit), start_(std::chrono::steady_clock::now()) {}
  void Start(std::string, std::uint64_t) override {}
  void Advance(std::uint64_t) override {
    if (limit_ <= 0) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (s > limit_) throw core::RuntimeFailure(fmt::format("the DEM run passed its time limit of {:.4g} s", limit_));
  }
  void Finish() override {}

 private:
  double limit_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

DemSimulator::DemSimulator(std::vector<Target> targets, const std::vector<Parameter>& parameters, double run_time_limit)
    : targets_(std::move(targets)), run_time_limit_(run_time_limit) {
  Overrides middle;
  for (const Parameter& p : parameters) middle.emplace_back(p.key, p.FromUnit(0.5));
  for (const Target& t : targets_) ReadScene(t.scene, middle);
}

std::vector<std::vector<double>> DemSimulator::Run(const Overrides& values, int realisations, std::uint64_t seed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Each scene once per seed.
  std::map<std::filesystem::path, std::vector<dem::SceneResult>> runs;
  for (const Target& t : targets_) {
    if (runs.count(t.scene) != 0) continue;
    dem::SceneConfig c = ReadScene(t.scene, values);
    c.output.vtk_every = 0;
    std::vector<dem::SceneResult>& results = runs[t.scene];
    for (int r = 0; r < realisations; ++r) {
      c.specimen.seed = seed + static_cast<std::uint64_t>(r);
      Deadline deadline(run_time_limit_);
      results.push_back(dem::RunScene(c, deadline));
    }
  }
  std::vector<std::vector<double>> out;
  for (const Target& t : targets_) {
    const std::vector<dem::SceneResult>& results = runs[t.scene];
    std::vector<double> v;
    if (t.field == "peak_stress_std_Pa") {
      // One value: the standard deviation of the peak across the realisations.
      double mean = 0, sq = 0;
      for (const auto& r : results) mean += r.peak_stress;
      mean /= static_cast<double>(results.size());
      for (const auto& r : results) sq += (r.peak_stress - mean) * (r.peak_stress - mean);
      v.push_back(results.size() > 1 ? std::sqrt(sq / static_cast<double>(results.size() - 1)) : nan);
    } else {
      for (const auto& r : results) {
        if (t.field == "peak_stress_Pa") {
          v.push_back(r.peak_stress);
        } else if (t.field == "crack_damage_stress_Pa") {
          v.push_back(r.crack_damage_stress.value_or(nan));
        } else if (t.field == "crack_damage_over_peak") {
          v.push_back(r.crack_damage_stress && r.peak_stress > 0 ? *r.crack_damage_stress / r.peak_stress : nan);
        } else if (t.field == "youngs_modulus_Pa") {
          v.push_back(r.youngs_modulus.value_or(nan));
        } else if (t.field == "poisson_ratio") {
          v.push_back(r.poisson_ratio.value_or(nan));
        } else {
          ROCKLAB_CHECK(false, "unknown target field " + t.field);
        }
      }
    }
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace rocklab::calibrate
