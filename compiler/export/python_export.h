// `revolvec export`: a checked reward program written out as one
// self-contained Python function, for people who want to use a reward in
// their own Python training code without revolvec. The function is named
// after the program, takes the inputs it declares by their schema names,
// carries the program's comments (a docstring and comments beside each
// `let` and component), and returns `(total, {component: value})`.
//
// It is generated from the checked program, so it computes what the
// interpreter and the JIT compute: the same operations in the same order,
// with small helpers written into the file where Python, numpy or torch
// would differ (docs/export.md lists them and the remaining ulp
// differences of library functions).
#pragma once

#include <string>

#include "compiler/checked/checked.h"
#include "compiler/export/python_flavour.h"
#include "compiler/syntax/ast.h"

namespace rv {

std::string export_python(const syntax::Program& syntax, const checked::Program& program, PythonFlavour flavour);

}  // namespace rv
