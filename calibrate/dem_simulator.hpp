// The DEM behind the calibration's Simulator interface: each target's scene file with the
// parameters set (calibrate/overrides.hpp) is read by the scene's own schema and run by
// dem::RunScene for the realisations' seeds; a scene shared by several targets runs once per seed.
#pragma once

#include <filesystem>
#include <vector>

#include "calibrate/problem.hpp"

namespace rocklab::calibrate {

class DemSimulator final : public Simulator {
 public:
  // Reads every target's scene once with the parameters at their bounds' middle, so that a
  // parameter key the scene does not know is an InputError before anything runs.
  // `run_time_limit` (s, 0: none): a DEM run that takes longer fails with a RuntimeFailure
  // saying so (checked at every history row of the scene).
  DemSimulator(std::vector<Target> targets, const std::vector<Parameter>& parameters, double run_time_limit = 0);
  std::vector<std::vector<double>> Run(const Overrides& values, int realisations, std::uint64_t seed) override;

 private:
  std::vector<Target> targets_;
  double run_time_limit_ = 0;
};

// The scene text of `scene` with `values`, as `rocklab dem run` reads it (InputError when the
// scene refuses a value).
std::string CalibratedScene(const std::filesystem::path& scene, const Overrides& values);

}  // namespace rocklab::calibrate
