// The small Python functions an exported reward calls where Python, numpy
// or torch would compute something other than the language does: NaN-
// propagating min and max, Python-style float `%`, division by zero and
// math-domain errors that must give IEEE inf/NaN instead of raising,
// wrapping int64 arithmetic, saturating float-to-int conversion, and
// reductions summed strictly left to right. The exporter collects the names
// a program needs and writes out only those (with the helpers they call).
#pragma once

#include <set>
#include <string>

#include "compiler/export/python_flavour.h"

namespace rv::pyexport {

// The source text of the helpers in `names` and of every helper they call,
// in a fixed order, for `flavour`. Unknown names throw std::logic_error.
std::string helper_source(const std::set<std::string>& names, PythonFlavour flavour);

}  // namespace rv::pyexport
