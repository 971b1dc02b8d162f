// The readers of shpb/record.hpp and shpb/scope.hpp for Python: what the reduction reads, before
// it reduces, so that a user can look at (or plot) the record as the reduction sees it.
#include "python/record_bindings.hpp"

#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/enum_names.hpp"
#include "python/convert.hpp"
#include "shpb/config.hpp"
#include "shpb/record.hpp"
#include "shpb/scope.hpp"

namespace py = pybind11;

namespace rocklab::python {
namespace {

// Sample i's time t0 + dt i, in the form shpb::BarRecord::Time gives it, for the scope and .raw
// traces.
std::vector<double> Times(double t0, double dt, std::size_t n) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = t0 + std::fma(dt, static_cast<double>(i), 0.0);
  return t;
}

py::object Optional(const std::optional<double>& v) {
  return v ? py::object(py::float_(*v)) : py::object(py::none());
}

py::dict GaugeDict(shpb::GaugeSignal&& g) {
  py::dict d;
  d["column"] = g.column;
  d["bar"] = std::string(core::EnumToString(g.bar));
  d["use"] = g.use;
  d["dropped"] = g.dropped;
  d["clip_level"] = Optional(g.clip_level);
  d["raw"] = Array(std::move(g.raw));
  d["strain"] = Array(std::move(g.strain));
  return d;
}

py::dict Record(const std::optional<std::string>& path, const std::string& text,
                const std::string& name, const std::string& base_dir) {
  const auto config = ReadConfig<shpb::ShpbConfig>(path, text, name, base_dir);
  shpb::BarRecord r;
  {
    py::gil_scoped_release release;
    r = shpb::LoadRecord(config);
  }
  py::dict out;
  out["source"] = r.source;
  out["raw_unit"] = r.raw_unit;
  std::vector<double> time(r.size());
  for (std::size_t i = 0; i < time.size(); ++i) time[i] = r.Time(i);
  out["time"] = Array(std::move(time));
  out["incident"] = Array(std::move(r.incident));
  out["transmitted"] = Array(std::move(r.transmitted));
  py::list gauges;
  for (shpb::GaugeSignal& g : r.gauges) gauges.append(GaugeDict(std::move(g)));
  out["gauges"] = std::move(gauges);
  return out;
}

py::list ReadScope(const std::string& path) {
  const std::optional<shpb::ScopeFormat> format = shpb::SniffScopeFormat(path);
  if (!format) {
    throw py::value_error(path +
                          ": not a scope export (Tektronix .isf or .csv, LeCroy .trc, PicoScope "
                          ".csv); a plain CSV table is read through a reduce config");
  }
  std::vector<shpb::ScopeTrace> traces;
  {
    py::gil_scoped_release release;
    traces = shpb::ReadScopeFile(path, *format);
  }
  py::list out;
  for (shpb::ScopeTrace& t : traces) {
    py::dict d;
    d["name"] = t.name;
    d["time"] = Array(Times(t.t0, t.dt, t.volts.size()));
    d["volts"] = Array(std::move(t.volts));
    d["low"] = Optional(t.low);
    d["high"] = Optional(t.high);
    out.append(std::move(d));
  }
  return out;
}

py::dict ReadLanl(const std::string& path) {
  shpb::LanlRaw raw;
  {
    py::gil_scoped_release release;
    raw = shpb::ReadLanlRaw(path);
  }
  py::dict out;
  out["properties"] = raw.properties;
  out["time"] = Array(Times(raw.t0, raw.dt, raw.incident.size()));
  out["incident"] = Array(std::move(raw.incident));
  out["transmitted"] = Array(std::move(raw.transmitted));
  return out;
}

}  // namespace

void BindRecords(py::module_& m) {
  m.def("shpb_record", &Record, py::arg("path"), py::arg("text"), py::arg("name"),
        py::arg("base_dir"), "The bar record a reduce config reads, in strain and in file units.");
  m.def("shpb_read_scope", &ReadScope, py::arg("path"),
        "Every trace of an oscilloscope export, in volts on its own time base.");
  m.def("shpb_read_lanl_raw", &ReadLanl, py::arg("path"),
        "A LANL .raw file: its properties and its two waveforms in volts.");
}

}  // namespace rocklab::python
