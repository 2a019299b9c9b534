// The tasks' declarations and simulators, bound for Python (py_task.cpp).
#pragma once

#include <pybind11/pybind11.h>

namespace rv::py {

void bind_task(pybind11::module_& m);

}  // namespace rv::py
