// history.h5: every evaluation of a calibration, for h5py, HDFView and MATLAB.
//   /evaluations/index (int64 [N]), stage (uint8 [N]: 0 design, 1 surrogate, 2 local, 3 global, 4
//   scaled), ok (uint8 [N]), parameters (float64 [N, P], attribute "columns": the keys,
//   comma-separated), mean and spread (float64 [N, T], "columns": the target names), objective,
//   objective_scatter (float64 [N]), wall_time (float64 [N], s); /targets/value,
//   /targets/uncertainty (float64 [T], "columns": the names).
// Failed evaluations hold NaN means and objective.
#pragma once

#include <filesystem>
#include <vector>

#include "calibrate/problem.hpp"

namespace rocklab::calibrate {

void WriteHistoryH5(const std::filesystem::path& path, const std::vector<Evaluation>& evaluations,
                    const std::vector<Parameter>& parameters, const std::vector<Target>& targets);

}  // namespace rocklab::calibrate
