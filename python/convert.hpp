// What the bindings hand Python: JSON as Python values, vectors as numpy arrays.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <vector>

namespace rocklab::python {

// A JSON value as the Python value json.loads would give.
pybind11::object ToPython(const nlohmann::json& j);

// A numpy array that owns the vector's memory (moved, not copied).
pybind11::array_t<double> Array(std::vector<double>&& v);

}  // namespace rocklab::python
