// rocklab's libraries for Python (module rocklab._rocklab; the package's Python files wrap it).
//
// Configs arrive as a file path or as TOML text (the package writes a dict as TOML), and are
// read by the same schemas as the CLI's, so a bad key raises rocklab.ConfigError with the
// file/line/key messages the CLI prints. Results come back as the CLI's summary.json results
// (the same numbers) plus the histories as numpy arrays that own the C++ vectors (no copy). The
// GIL is released around the C++ work; a progress callback takes it back to run.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/output_folder.hpp"
#include "core/progress.hpp"
#include "core/version.hpp"
#include "dem/config.hpp"
#include "dem/output.hpp"
#include "dem/scene.hpp"
#include "python/calibrate_bindings.hpp"
#include "python/convert.hpp"
#include "python/dic_bindings.hpp"
#include "python/record_bindings.hpp"
#include "shpb/config.hpp"
#include "shpb/record.hpp"
#include "shpb/reduce.hpp"
#include "shpb/report.hpp"

namespace py = pybind11;

namespace rocklab::python {
namespace {

py::dict ReductionDict(const shpb::ShpbConfig& config, shpb::ReduceResult&& r) {
  py::dict out;
  out["results"] = ToPython(shpb::ReductionSummary(r, config));
  out["config"] = ToPython(core::ConfigToJson(config));
  py::dict h;
  h["time"] = Array(std::move(r.time));
  h["stress"] = Array(std::move(r.stress));
  h["strain"] = Array(std::move(r.strain));
  h["strain_rate"] = Array(std::move(r.strain_rate));
  h["incident"] = Array(std::move(r.incident));
  h["reflected"] = Array(std::move(r.reflected));
  h["transmitted"] = Array(std::move(r.transmitted));
  h["front_force"] = Array(std::move(r.front_force));
  h["back_force"] = Array(std::move(r.back_force));
  h["stress_1wave"] = Array(std::move(r.stress_1wave));
  h["stress_2wave"] = Array(std::move(r.stress_2wave));
  h["stress_3wave"] = Array(std::move(r.stress_3wave));
  h["strain_rate_1wave"] = Array(std::move(r.strain_rate_1wave));
  h["strain_rate_2wave"] = Array(std::move(r.strain_rate_2wave));
  h["strain_rate_3wave"] = Array(std::move(r.strain_rate_3wave));
  out["history"] = std::move(h);
  return out;
}

// A 1-D array of doubles as a vector (numpy converts other dtypes).
std::vector<double> VectorOf(const py::handle& a, const char* what) {
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!array || array.ndim() != 1)
    throw py::value_error(std::string("signals: ") + what + " is not a 1-D array of numbers");
  return {array.data(), array.data() + array.size()};
}

py::dict ShpbReduce(const std::optional<std::string>& path, const std::string& text,
                    const std::string& name, const std::string& base_dir,
                    const py::object& signals) {
  const auto config = ReadConfig<shpb::ShpbConfig>(path, text, name, base_dir);
  std::optional<shpb::BarRecord> given;
  if (!signals.is_none()) {
    given = shpb::StrainRecordOf("signals", VectorOf(signals["time"], "time"),
                                 VectorOf(signals["incident"], "incident"),
                                 VectorOf(signals["transmitted"], "transmitted"));
  }
  shpb::ReduceResult result;
  {
    py::gil_scoped_release release;
    result = given ? shpb::Reduce(config, *given) : shpb::Reduce(config, shpb::LoadRecord(config));
  }
  return ReductionDict(config, std::move(result));
}

py::dict HistoryDict(const std::vector<dem::HistoryRow>& rows) {
  const auto column = [&rows](auto field) {
    std::vector<double> v;
    v.reserve(rows.size());
    for (const dem::HistoryRow& h : rows) v.push_back(static_cast<double>(field(h)));
    return Array(std::move(v));
  };
  using Row = const dem::HistoryRow&;
  py::dict h;
  h["time"] = column([](Row r) { return r.time; });
  h["platen_displacement"] = column([](Row r) { return r.displacement; });
  h["force"] = column([](Row r) { return r.force; });
  h["front_force"] = column([](Row r) { return r.front_force; });
  h["back_force"] = column([](Row r) { return r.back_force; });
  h["stress"] = column([](Row r) { return r.stress; });
  h["axial_strain"] = column([](Row r) { return r.strain; });
  h["lateral_strain"] = column([](Row r) { return r.lateral_strain; });
  h["volumetric_strain"] = column([](Row r) { return r.volumetric_strain; });
  h["broken_tension"] = column([](Row r) { return r.broken_tension; });
  h["broken_shear"] = column([](Row r) { return r.broken_shear; });
  h["kinetic_energy"] = column([](Row r) { return r.energies.kinetic; });
  h["bond_energy"] = column([](Row r) { return r.energies.bond; });
  h["contact_energy"] = column([](Row r) { return r.energies.contact; });
  h["friction_work"] = column([](Row r) { return r.energies.friction; });
  h["damping_work"] = column([](Row r) { return r.energies.damping; });
  h["boundary_work"] = column([](Row r) { return r.energies.boundary; });
  return h;
}

py::dict CracksDict(const std::vector<dem::BreakEvent>& breaks) {
  std::vector<double> t, x, y, z, stress;
  py::list mode;
  for (const dem::BreakEvent& b : breaks) {
    t.push_back(b.time), x.push_back(b.position.x), y.push_back(b.position.y);
    z.push_back(b.position.z), stress.push_back(b.stress);
    mode.append(b.mode == dem::BreakMode::kTension ? "tension" : "shear");
  }
  py::dict c;
  c["time"] = Array(std::move(t));
  c["x"] = Array(std::move(x));
  c["y"] = Array(std::move(y));
  c["z"] = Array(std::move(z));
  c["stress_at_break"] = Array(std::move(stress));
  c["mode"] = std::move(mode);
  return c;
}

// The particles' last state, copied when the run ends (the scene's observer).
struct ParticleState {
  std::vector<double> position, velocity, angular_velocity, radius, damage;
  std::vector<std::int32_t> grain;
  void Take(const dem::Engine& e) {
    const dem::Particles& p = e.particles();
    position.clear(), velocity.clear(), angular_velocity.clear();
    for (std::size_t k = 0; k < p.size(); ++k) {
      position.insert(position.end(), {p.position[k].x, p.position[k].y, p.position[k].z});
      velocity.insert(velocity.end(), {p.velocity[k].x, p.velocity[k].y, p.velocity[k].z});
      const dem::Vec3& w = p.angular_velocity[k];
      angular_velocity.insert(angular_velocity.end(), {w.x, w.y, w.z});
    }
    radius = p.radius, grain = p.grain, damage = dem::BondDamage(e);
  }
  py::dict ToDict() {
    const auto rows = [](std::vector<double>&& v) {
      const auto n = static_cast<py::ssize_t>(v.size() / 3);
      return Array(std::move(v)).reshape({n, py::ssize_t{3}});
    };
    py::dict d;
    d["position"] = rows(std::move(position));
    d["velocity"] = rows(std::move(velocity));
    d["angular_velocity"] = rows(std::move(angular_velocity));
    d["radius"] = Array(std::move(radius));
    d["damage"] = Array(std::move(damage));
    d["grain"] = py::array_t<std::int32_t>(static_cast<py::ssize_t>(grain.size()), grain.data());
    return d;
  }
};

// A scene's effective config (defaults included), or ConfigError: what rocklab.dem.Scene checks.
py::object DemConfig(const std::optional<std::string>& path, const std::string& text,
                     const std::string& name, const std::string& base_dir) {
  return ToPython(core::ConfigToJson(ReadConfig<dem::SceneConfig>(path, text, name, base_dir)));
}

py::dict DemRun(const std::optional<std::string>& path, const std::string& text,
                const std::string& name, const std::string& base_dir, py::object progress,
                double interval) {
  const auto config = ReadConfig<dem::SceneConfig>(path, text, name, base_dir);
  CallbackProgress report(std::move(progress), interval);
  dem::SceneResult r;
  ParticleState last;
  double wall = 0;
  {
    py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    r = dem::RunScene(config, report, [&last](const dem::Engine& e, dem::Observed call) {
      if (call == dem::Observed::kLast) last.Take(e);
    });
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  report.RaiseIfFailed();
  py::dict out;
  out["results"] = ToPython(dem::RunSummary(config, r, wall));
  out["config"] = ToPython(core::ConfigToJson(config));
  out["history"] = HistoryDict(r.history);
  out["cracks"] = CracksDict(r.breaks);
  out["particles"] = last.ToDict();
  return out;
}

// The output folder of a library call that writes one (the config's file among its inputs, so
// that it is never replaced).
core::OutputFolder FolderFor(const std::string& out, bool force,
                             const std::optional<std::string>& path) {
  std::vector<std::filesystem::path> inputs;
  if (path) inputs.emplace_back(*path);
  return core::OutputFolder::Begin(out, force, inputs);
}

py::dict DemStudy(const std::optional<std::string>& path, const std::string& text,
                  const std::string& name, const std::string& base_dir, int realisations,
                  int threads, const std::string& out, bool force, py::object progress,
                  double interval) {
  const auto config = ReadConfig<dem::SceneConfig>(path, text, name, base_dir);
  if (realisations < 1) throw py::value_error("realisations: at least 1");
  CallbackProgress report(std::move(progress), interval);
  auto folder = FolderFor(out, force, path);
  dem::StudyOutcome s;
  {
    py::gil_scoped_release release;
    s = dem::StudyAndWrite(config, realisations, threads, folder, report);
    folder.Commit();
  }
  report.RaiseIfFailed();
  py::dict d;
  d["results"] = ToPython(s.results);
  d["folder"] = folder.final_path().string();
  return d;
}

py::dict DemGrains(const std::optional<std::string>& path, const std::string& text,
                   const std::string& name, const std::string& base_dir, const std::string& out,
                   bool force) {
  const auto config = ReadConfig<dem::SceneConfig>(path, text, name, base_dir);
  dem::RequireGrains(config);
  auto folder = FolderFor(out, force, path);
  dem::GrainsOutcome g;
  {
    py::gil_scoped_release release;
    g = dem::DrawGrains(config, folder);
    folder.Commit();
  }
  py::dict d;
  d["results"] = ToPython(g.results);
  d["folder"] = folder.final_path().string();
  return d;
}

// rocklab.ConfigError(message) with .errors: one dict (file, line, column, key, what,
// expected) a problem; rocklab.NumericalError(message) with .step, .time, .entity.
void RegisterErrors(py::module_& m) {
  static py::exception<core::InputError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<core::NumericalError> numerical_error(m, "NumericalError",
                                                             PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const core::InputError& e) {
      std::string message;
      py::list errors;
      for (const core::Error& err : e.errors()) {
        message += (message.empty() ? "" : "\n") + err.ToString();
        py::dict d;
        d["file"] = err.where.file, d["line"] = err.where.line, d["column"] = err.where.column;
        d["key"] = err.where.key, d["what"] = err.what, d["expected"] = err.expected;
        errors.append(std::move(d));
      }
      py::object instance = py::reinterpret_borrow<py::object>(config_error.ptr())(message);
      instance.attr("errors") = std::move(errors);
      PyErr_SetObject(config_error.ptr(), instance.ptr());
    } catch (const core::NumericalError& e) {
      py::object instance = py::reinterpret_borrow<py::object>(numerical_error.ptr())(e.what());
      instance.attr("step") = py::cast(e.context().step);
      instance.attr("time") = py::cast(e.context().time);
      instance.attr("entity") = py::cast(e.context().entity);
      PyErr_SetObject(numerical_error.ptr(), instance.ptr());
    }
  });
}

}  // namespace
}  // namespace rocklab::python

PYBIND11_MODULE(_rocklab, m) {
  using namespace rocklab::python;
  m.doc() = "rocklab's C++ libraries (use the rocklab package, which wraps this module)";
  m.attr("__version__") = std::string(rocklab::core::kVersion);
  RegisterErrors(m);
  BindCalibrate(m);
  BindDic(m);
  BindRecords(m);
  m.def("shpb_reduce", &ShpbReduce, py::arg("path"), py::arg("text"), py::arg("name"),
        py::arg("base_dir"), py::arg("signals"),
        "Reduces a bar record: the config from `path`, else from TOML `text`; `signals` a "
        "mapping of time, incident and transmitted arrays (strain), or None for the config's "
        "file.");
  m.def("dem_study", &DemStudy, py::arg("path"), py::arg("text"), py::arg("name"),
        py::arg("base_dir"), py::arg("realisations"), py::arg("threads"), py::arg("out"),
        py::arg("force"), py::arg("progress"), py::arg("interval"),
        "Runs a study over seeds and writes what `rocklab dem study` writes into `out`.");
  m.def("dem_grains", &DemGrains, py::arg("path"), py::arg("text"), py::arg("name"),
        py::arg("base_dir"), py::arg("out"), py::arg("force"),
        "Draws the grains and writes what `rocklab dem grains` writes into `out`.");
  m.def("dem_config", &DemConfig, py::arg("path"), py::arg("text"), py::arg("name"),
        py::arg("base_dir"), "A scene's effective config, defaults included.");
  m.def("dem_run", &DemRun, py::arg("path"), py::arg("text"), py::arg("name"), py::arg("base_dir"),
        py::arg("progress"), py::arg("interval"),
        "Runs a DEM scene to its stop rule; `progress(label, done, total)` is called at most "
        "every `interval` seconds.");
}
