#include "calibrate/history.hpp"

#include <cstdint>
#include <string>

#include "core/hdf5_io.hpp"

namespace rocklab::calibrate {

void WriteHistoryH5(const std::filesystem::path& path, const std::vector<Evaluation>& evaluations,
                    const std::vector<Parameter>& parameters, const std::vector<Target>& targets) {
  const std::size_t n = evaluations.size(), p = parameters.size(), t = targets.size();
  std::vector<std::int64_t> index;
  std::vector<std::uint8_t> stage, ok;
  std::vector<double> values, mean, spread, objective, scatter, wall;
  for (const Evaluation& e : evaluations) {
    index.push_back(static_cast<std::int64_t>(e.index));
    stage.push_back(static_cast<std::uint8_t>(e.stage));
    ok.push_back(e.ok ? 1 : 0);
    values.insert(values.end(), e.values.begin(), e.values.end());
    mean.insert(mean.end(), e.mean.begin(), e.mean.end());
    spread.insert(spread.end(), e.spread.begin(), e.spread.end());
    objective.push_back(e.objective);
    scatter.push_back(e.scatter);
    wall.push_back(e.wall_time);
  }
  std::string keys, names;
  for (const Parameter& q : parameters) keys += (keys.empty() ? "" : ",") + q.Label();
  for (const Target& g : targets) names += (names.empty() ? "" : ",") + g.name;
  std::vector<double> value, uncertainty;
  for (const Target& g : targets) {
    value.push_back(g.value);
    uncertainty.push_back(g.uncertainty);
  }
  core::H5Writer h5(path);
  h5.Write<std::int64_t>("/evaluations/index", index, {n}, "",
                         "in the order the search asked for them");
  h5.Write<std::uint8_t>("/evaluations/stage", stage, {n}, "",
                         "0 design, 1 surrogate, 2 local, 3 global, 4 scaled");
  h5.Write<std::uint8_t>("/evaluations/ok", ok, {n}, "", "1: the DEM runs succeeded");
  h5.Write<double>("/evaluations/parameters", values, {n, p}, "",
                   "parameter values, one column per key (attribute columns)");
  h5.SetAttribute("/evaluations/parameters", "columns", keys);
  h5.Write<double>("/evaluations/mean", mean, {n, t}, "",
                   "each target's mean over the realisations (SI)");
  h5.SetAttribute("/evaluations/mean", "columns", names);
  h5.Write<double>("/evaluations/spread", spread, {n, t}, "",
                   "each target's standard deviation over the realisations (SI)");
  h5.SetAttribute("/evaluations/spread", "columns", names);
  h5.Write<double>("/evaluations/objective", objective, {n}, "",
                   "sum of squared normalised misfits");
  h5.Write<double>("/evaluations/objective_scatter", scatter, {n}, "",
                   "what seed noise leaves in the objective");
  h5.Write<double>("/evaluations/wall_time", wall, {n}, "s", "wall time of the evaluation");
  h5.Write<double>("/targets/value", value, {t}, "", "measured values (SI)");
  h5.SetAttribute("/targets/value", "columns", names);
  h5.Write<double>("/targets/uncertainty", uncertainty, {t}, "",
                   "one standard deviation of each (SI)");
  h5.Commit();
}

}  // namespace rocklab::calibrate
