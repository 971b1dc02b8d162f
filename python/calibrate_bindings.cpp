// rocklab.calibrate for Python: the calibration's staged search (design, surrogate, BOBYQA) over
// a Python simulator, so that a user's own model takes the DEM's place, and the whole DEM
// calibration of `rocklab calibrate`, its runs in worker processes of this interpreter.
#include "python/calibrate_bindings.hpp"

#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "calibrate/dem_simulator.hpp"
#include "calibrate/problem.hpp"
#include "calibrate/run.hpp"
#include "calibrate/strategy.hpp"
#include "core/progress.hpp"
#include "python/convert.hpp"

namespace py = pybind11;

namespace rocklab::python {
namespace {

// The Python simulate(values, realisations, seed) behind calibrate's Simulator interface: values
// a dict key -> value, the answer a dict target name -> a number or one number a realisation.
class PythonSimulator final : public calibrate::Simulator {
 public:
  PythonSimulator(py::object simulate, std::vector<calibrate::Target> targets)
      : simulate_(std::move(simulate)), targets_(std::move(targets)) {}

  std::vector<std::vector<double>> Run(const calibrate::Overrides& values, int realisations,
                                       std::uint64_t seed) override {
    py::gil_scoped_acquire gil;
    py::dict args;
    for (const auto& [key, value] : values) args[py::str(key)] = value;
    const py::object got = simulate_(args, realisations, seed);
    std::vector<std::vector<double>> out;
    for (const calibrate::Target& t : targets_) out.push_back(Readings(got, t, realisations));
    return out;
  }

 private:
  static std::vector<double> Readings(const py::object& got, const calibrate::Target& t,
                                      int realisations) {
    if (!py::isinstance<py::dict>(got) || !got.contains(t.name)) {
      throw std::runtime_error("the simulator returned no reading for target '" + t.name + "'");
    }
    const py::object v = got[py::str(t.name)];
    if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v))
      return std::vector<double>(static_cast<std::size_t>(realisations), v.cast<double>());
    auto values = v.cast<std::vector<double>>();
    if (values.size() != static_cast<std::size_t>(realisations)) {
      throw std::runtime_error("target '" + t.name + "': " + std::to_string(values.size()) +
                               " readings for " + std::to_string(realisations) + " realisations");
    }
    return values;
  }
  py::object simulate_;
  std::vector<calibrate::Target> targets_;
};

calibrate::Parameter ParameterOf(const py::dict& d) {
  calibrate::Parameter p;
  p.key = d["key"].cast<std::string>();
  p.min = d["min"].cast<double>();
  p.max = d["max"].cast<double>();
  const std::string scaling = d.contains("scaling") ? d["scaling"].cast<std::string>() : "linear";
  if (scaling != "linear" && scaling != "log")
    throw py::value_error("parameter " + p.key + ": scaling \"" + scaling +
                          "\", not linear or log");
  p.scaling = scaling == "log" ? calibrate::Scaling::kLog : calibrate::Scaling::kLinear;
  if (!(p.min < p.max) || (scaling == "log" && !(p.min > 0)))
    throw py::value_error("parameter " + p.key + ": min < max (and min > 0 for log)");
  return p;
}

calibrate::Target TargetOf(const py::dict& d) {
  calibrate::Target t;
  t.name = d["name"].cast<std::string>();
  t.field = t.name;
  t.value = d["value"].cast<double>();
  t.uncertainty = d["uncertainty"].cast<double>();
  t.weight = d.contains("weight") ? d["weight"].cast<double>() : 1.0;
  if (!(t.uncertainty > 0) || !std::isfinite(t.value) || !(t.weight > 0))
    throw py::value_error("target " + t.name + ": a finite value, uncertainty > 0, weight > 0");
  return t;
}

py::dict Search(const py::list& parameters, const py::list& targets, py::object simulate,
                int budget, int realisations, std::uint64_t seed) {
  std::vector<calibrate::Parameter> ps;
  for (const py::handle& p : parameters) ps.push_back(ParameterOf(p.cast<py::dict>()));
  std::vector<calibrate::Target> ts;
  for (const py::handle& t : targets) ts.push_back(TargetOf(t.cast<py::dict>()));
  PythonSimulator simulator(std::move(simulate), ts);
  calibrate::SearchOptions o;
  o.budget = budget;
  o.realisations = realisations;
  o.seed = seed;
  o.threads = 1;  // the simulator holds the GIL while it runs: one evaluation at a time
  core::NullProgress progress;
  calibrate::SearchResult r;
  {
    py::gil_scoped_release release;
    r = calibrate::Search(ps, ts, simulator, o, nullptr, progress);
  }
  py::list evaluations;
  for (const calibrate::Evaluation& e : r.evaluations) evaluations.append(ToPython(ToJson(e)));
  py::dict best;
  for (std::size_t k = 0; k < ps.size(); ++k)
    best[py::str(ps[k].key)] = r.evaluations.at(r.best).values.at(k);
  py::dict out;
  out["evaluations"] = std::move(evaluations);
  out["best"] = r.best;
  out["best_values"] = std::move(best);
  out["stopped_by"] = r.stopped_by;
  return out;
}

// `rocklab calibrate CONFIG --out OUT` (or --resume OUT) with its DEM runs in `worker`.
py::dict CalibrateRun(const std::string& config, const std::string& out, bool force, bool resume,
                      const std::vector<std::string>& worker, py::object progress,
                      double interval) {
  CallbackProgress report(std::move(progress), interval);
  const calibrate::CalibrationSettings settings{false, false, {}, worker};
  calibrate::CalibrationOutcome c;
  {
    py::gil_scoped_release release;
    c = resume ? calibrate::ResumeCalibration(out, settings, report)
               : calibrate::StartCalibration(config, out, force, settings, report);
  }
  report.RaiseIfFailed();
  py::list evaluations;
  for (const calibrate::Evaluation& e : c.search.evaluations)
    evaluations.append(ToPython(ToJson(e)));
  py::dict out_dict;
  out_dict["results"] = ToPython(c.results);
  out_dict["evaluations"] = std::move(evaluations);
  out_dict["folder"] = out;
  return out_dict;
}

}  // namespace

void BindCalibrate(py::module_& m) {
  m.def("calibrate_search", &Search, py::arg("parameters"), py::arg("targets"), py::arg("simulate"),
        py::arg("budget"), py::arg("realisations"), py::arg("seed"),
        "The staged search over a Python simulate(values, realisations, seed).");
  m.def("calibrate_run", &CalibrateRun, py::arg("config"), py::arg("out"), py::arg("force"),
        py::arg("resume"), py::arg("worker"), py::arg("progress"), py::arg("interval"),
        "A DEM calibration as `rocklab calibrate` runs it, its runs in `worker` processes.");
  m.def(
      "calibrate_worker", [] { calibrate::ServeDemRunsOnStdio(); },
      py::call_guard<py::gil_scoped_release>(),
      "Serves a calibration's DEM runs on stdin and stdout until stdin ends.");
}

}  // namespace rocklab::python
