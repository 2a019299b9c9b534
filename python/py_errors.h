// The package's exceptions and the diagnostics they carry.
//
// Everything that goes wrong in revolvec reaches Python as an exception,
// never a crash: a program that does not check raises CheckError, whose
// `.diagnostics` are Diagnostic objects (their str() is the text `revolvec
// check` prints); bad reward inputs raise InputError (a ValueError) or
// TypeError; a non-finite reward under the "error" policy raises
// NonFiniteError (an ArithmeticError); a closed reward raises ClosedError.
// The exception types are created once, when the module is imported.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "compiler/diagnostics/diagnostic.h"
#include "compiler/source/source_file.h"

namespace rv::py {

namespace pyb = pybind11;

// One diagnostic as Python sees it: plain fields, and its rendered text.
struct PyDiagnostic {
  std::string severity;  // "error" | "warning"
  std::string code, file, message;
  uint32_t line = 0, column = 0, end_line = 0, end_column = 0;  // 0: the whole file
  std::vector<std::string> notes, helps;
  std::string text;  // as `revolvec check` prints it, with the source and caret lines
};

std::vector<PyDiagnostic> to_python(const std::vector<Diagnostic>& diags, const SourceFile* source,
                                    const std::string& file);

// Creates the exception types in `m` and binds Diagnostic.
void bind_errors(pyb::module_& m);

// Raise the package's exceptions (each throws pybind11::error_already_set).
[[noreturn]] void raise_check_error(const std::string& message, std::vector<PyDiagnostic> diags);
[[noreturn]] void raise_input_error(const std::string& message);
[[noreturn]] void raise_nonfinite_error(const std::string& message);
[[noreturn]] void raise_closed_error(const std::string& message);

}  // namespace rv::py
