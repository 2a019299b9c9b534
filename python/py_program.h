// A checked program as the Python package holds it.
//
// `revolvec.check` runs the front end (compiler/frontend.h) on a text and
// keeps everything the later calls need in one shared ProgramData: the
// source (for diagnostics), the syntax tree (fmt, diff), the checked program
// (compile) and the schema it was checked against (the rewards' input
// layout). A compiled reward holds the same shared pointer, so deleting the
// Program object in Python never invalidates a reward made from it.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <optional>

#include "compiler/frontend.h"
#include "compiler/schema/schema.h"
#include "envs/registry.h"

namespace rv::py {

struct ProgramData {
  std::shared_ptr<const envs::Task> task;  // keeps the task's schemas alive (when --task)
  std::optional<Schema> own_schema;        // a schema given as text
  FrontendResult result;                   // ok(): source, syntax and checked are set
  const Schema* schema = nullptr;          // what the program was checked against
};

void bind_program(pybind11::module_& m);

}  // namespace rv::py
