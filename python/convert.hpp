// What the bindings share: JSON as Python values, vectors as numpy arrays, configs read by the
// CLI's schemas.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/config.hpp"

namespace rocklab::python {

// A JSON value as the Python value json.loads would give.
pybind11::object ToPython(const nlohmann::json& j);

// A numpy array that owns the vector's memory (moved, not copied).
pybind11::array_t<double> Array(std::vector<double>&& v);

// A config from a path, or from TOML text standing for `name` (relative paths from base_dir).
template <class Config>
Config ReadConfig(const std::optional<std::string>& path, const std::string& text,
                  const std::string& name, const std::string& base_dir) {
  if (path) return core::LoadConfig<Config>(*path);
  return core::ParseConfig<Config>(core::ConfigDocument::Parse(text, name, base_dir));
}

}  // namespace rocklab::python
