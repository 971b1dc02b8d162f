// rocklab._rocklab's bar record readers: a reduce config's record, a scope export's traces and a
// LANL .raw file, as numpy arrays.
#pragma once

#include <pybind11/pybind11.h>

namespace rocklab::python {

void BindRecords(pybind11::module_& m);

}  // namespace rocklab::python
