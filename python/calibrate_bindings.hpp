// rocklab._rocklab.calibrate_search: the calibration's search over a Python simulator.
#pragma once

#include <pybind11/pybind11.h>

namespace rocklab::python {

void BindCalibrate(pybind11::module_& m);

}  // namespace rocklab::python
