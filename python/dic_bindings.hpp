// rocklab._rocklab.dic_track: the DIC tracker on a config's frames or on numpy arrays.
#pragma once

#include <pybind11/pybind11.h>

namespace rocklab::python {

void BindDic(pybind11::module_& m);

}  // namespace rocklab::python
