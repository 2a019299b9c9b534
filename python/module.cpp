// The extension module revolvec._core: the bindings of each part, in the
// order a user meets them. revolvec/__init__.py is the package's face; it
// reads files, resolves paths and re-exports what is public.
#include <pybind11/pybind11.h>

#include "python/py_errors.h"
#include "python/py_program.h"
#include "python/py_reward.h"
#include "python/py_task.h"

PYBIND11_MODULE(_core, m) {
  m.doc() = "revolvec's compiler, JIT and simulators (see the revolvec package)";
  rv::py::bind_errors(m);
  rv::py::bind_program(m);
  rv::py::bind_reward(m);
  rv::py::bind_task(m);
}
