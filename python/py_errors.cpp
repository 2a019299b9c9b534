// The exception types and the Diagnostic class (py_errors.h).
#include "python/py_errors.h"

#include <pybind11/stl.h>

#include "compiler/diagnostics/render.h"

namespace rv::py {

namespace {

// Created at import and never freed: the interpreter owns them until exit.
PyObject* check_error = nullptr;
PyObject* input_error = nullptr;
PyObject* nonfinite_error = nullptr;
PyObject* closed_error = nullptr;

PyObject* new_exception(pyb::module_& m, const char* name, PyObject* base, const char* doc) {
  std::string qualified = std::string("revolvec.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (!type) throw pyb::error_already_set();
  Py_INCREF(type);
  m.add_object(name, pyb::handle(type));
  return type;
}

[[noreturn]] void raise(PyObject* type, const std::string& message) {
  PyErr_SetString(type, message.c_str());
  throw pyb::error_already_set();
}

}  // namespace

std::vector<PyDiagnostic> to_python(const std::vector<Diagnostic>& diags, const SourceFile* source,
                                    const std::string& file) {
  std::vector<PyDiagnostic> out;
  for (const Diagnostic& d : diags) {
    PyDiagnostic p;
    p.severity = d.severity == Severity::Error ? "error" : "warning";
    p.code = d.code;
    p.file = d.file.empty() ? file : d.file;
    p.message = d.message;
    p.line = d.span.line;
    p.column = d.span.column;
    p.end_line = d.span.end_line;
    p.end_column = d.span.end_column;
    p.notes = d.notes;
    p.helps = d.helps;
    p.text = render_text({d}, source, file);
    while (!p.text.empty() && p.text.back() == '\n') p.text.pop_back();
    out.push_back(std::move(p));
  }
  return out;
}

void raise_check_error(const std::string& message, std::vector<PyDiagnostic> diags) {
  pyb::object type = pyb::reinterpret_borrow<pyb::object>(check_error);
  pyb::object error = type(message);
  error.attr("diagnostics") = pyb::cast(std::move(diags));
  PyErr_SetObject(check_error, error.ptr());
  throw pyb::error_already_set();
}

void raise_input_error(const std::string& message) { raise(input_error, message); }
void raise_nonfinite_error(const std::string& message) { raise(nonfinite_error, message); }
void raise_closed_error(const std::string& message) { raise(closed_error, message); }

void bind_errors(pyb::module_& m) {
  pyb::class_<PyDiagnostic>(m, "Diagnostic", "One compiler message: where, what, and what to do about it.")
      .def_readonly("severity", &PyDiagnostic::severity)
      .def_readonly("code", &PyDiagnostic::code)
      .def_readonly("file", &PyDiagnostic::file)
      .def_readonly("line", &PyDiagnostic::line)
      .def_readonly("column", &PyDiagnostic::column)
      .def_readonly("end_line", &PyDiagnostic::end_line)
      .def_readonly("end_column", &PyDiagnostic::end_column)
      .def_readonly("message", &PyDiagnostic::message)
      .def_readonly("notes", &PyDiagnostic::notes)
      .def_readonly("helps", &PyDiagnostic::helps)
      .def("__str__", [](const PyDiagnostic& d) { return d.text; })
      .def("__repr__", [](const PyDiagnostic& d) {
        return "<Diagnostic " + d.code + " " + d.file + ":" + std::to_string(d.line) + ":" +
               std::to_string(d.column) + ": " + d.message + ">";
      });
  check_error = new_exception(m, "CheckError", PyExc_ValueError,
                              "A reward program did not check; `.diagnostics` says why.");
  input_error = new_exception(m, "InputError", PyExc_ValueError,
                              "Reward inputs of the wrong shape, a missing or an unknown variable.");
  nonfinite_error = new_exception(m, "NonFiniteError", PyExc_ArithmeticError,
                                  "A reward output was NaN or infinite under the 'error' policy.");
  closed_error = new_exception(m, "ClosedError", PyExc_RuntimeError,
                               "The reward (or task) was closed and its code freed.");
}

}  // namespace rv::py
