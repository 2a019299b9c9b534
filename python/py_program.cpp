// check, Program, fmt, diff and builtins (py_program.h). The Python layer
// (revolvec/__init__.py) reads files and passes texts with their names.
#include "python/py_program.h"

#include <pybind11/stl.h>

#include "compiler/builtins/builtins.h"
#include "compiler/diagnostics/render.h"
#include "compiler/diff/program_diff.h"
#include "compiler/syntax/printer.h"
#include "envs/schemas.h"
#include "python/py_errors.h"
#include "python/py_reward.h"

namespace rv::py {

namespace {

using Text = std::pair<std::string, std::string>;  // (name, text)

[[noreturn]] void raise_front_end_errors(const FrontendResult& r, const std::string& name) {
  std::vector<Diagnostic> diags = r.diags.sorted();
  const SourceFile* source = r.source ? &*r.source : nullptr;
  std::string text = render_text(diags, source, name);
  std::size_t errors = r.diags.error_count();
  text += name + ": " + std::to_string(errors) + (errors == 1 ? " error" : " errors");
  raise_check_error(text, to_python(diags, source, name));
}

Schema parse_schema_text(const Text& schema) {
  Diagnostics diags;
  SourceFile file(schema.first, schema.second);
  std::optional<Schema> parsed = parse_schema(file, diags);
  if (!parsed) {
    std::vector<Diagnostic> sorted = diags.sorted();
    raise_check_error(render_text(sorted, &file, schema.first) + schema.first + ": not a valid schema",
                      to_python(sorted, &file, schema.first));
  }
  return std::move(*parsed);
}

std::shared_ptr<const envs::Task> load_task_or_raise(const std::string& task) {
  try {
    return envs::load_task(task);
  } catch (const envs::TaskError& e) {
    raise_check_error(e.what(), {});
  }
}

std::shared_ptr<ProgramData> check(const Text& program, std::optional<std::string> task,
                                   std::optional<Text> schema, std::optional<std::string> env, bool lint) {
  auto data = std::make_shared<ProgramData>();
  FrontendOptions options;
  options.lint = lint;
  options.env_override = std::move(env);
  const SchemaLibrary* schemas = &envs::builtin_schemas();
  if (task) {
    data->task = load_task_or_raise(*task);
    schemas = &data->task->schemas();
    options.env_override = data->task->name();
  }
  if (schema) {
    data->own_schema = parse_schema_text(*schema);
    options.schema_override = &*data->own_schema;
  }
  data->result = check_text(program.first, program.second, *schemas, options);
  if (!data->result.ok()) raise_front_end_errors(data->result, program.first);
  data->schema = options.schema_override ? options.schema_override
                                         : schemas->find(data->result.checked->env);
  return data;
}

// The diagnostics that did not stop the check (warnings).
pybind11::list warnings_of(const ProgramData& data) {
  const FrontendResult& r = data.result;
  std::string name = r.source ? r.source->name() : "";
  return pybind11::cast(to_python(r.diags.sorted(), r.source ? &*r.source : nullptr, name));
}

std::vector<std::string> component_names(const ProgramData& data) {
  std::vector<std::string> names;
  for (const checked::Component& c : data.result.checked->components) names.push_back(c.name);
  return names;
}

std::vector<std::string> input_names(const ProgramData& data) {
  std::vector<std::string> names;
  for (const checked::Input& input : data.result.checked->inputs) {
    if (input.used) names.push_back(input.name);
  }
  return names;
}

syntax::Program parse_only(const Text& program) {
  FrontendOptions options;
  options.check = false;
  FrontendResult r = check_text(program.first, program.second, envs::builtin_schemas(), options);
  if (!r.ok() || !r.syntax) raise_front_end_errors(r, program.first);
  return std::move(*r.syntax);
}

std::string diff(const Text& before, const Text& after, const std::string& format) {
  if (format != "text" && format != "json") throw pybind11::value_error("format must be 'text' or 'json'");
  ProgramDiff d = diff_programs(parse_only(before), parse_only(after));
  DiffRenderOptions render{false, before.first, after.first};
  return format == "json" ? render_diff_json(d, render) : render_diff_text(d, render);
}

pybind11::list builtins() {
  pybind11::list out;
  for (const Builtin& b : all_builtins()) {
    pybind11::dict entry;
    entry["name"] = std::string(b.name);
    entry["signature"] = std::string(b.signature);
    entry["category"] = std::string(b.category);
    entry["doc"] = std::string(b.doc);
    out.append(entry);
  }
  return out;
}

}  // namespace

void bind_program(pybind11::module_& m) {
  namespace pyb = pybind11;
  pyb::class_<ProgramData, std::shared_ptr<ProgramData>>(m, "Program", "A reward program that checked.")
      .def_property_readonly("name", [](const ProgramData& d) { return d.result.checked->name; })
      .def_property_readonly("env", [](const ProgramData& d) { return d.result.checked->env; })
      .def_property_readonly("file", [](const ProgramData& d) { return d.result.source->name(); })
      .def_property_readonly("source", [](const ProgramData& d) { return d.result.source->text(); })
      .def_property_readonly("components", &component_names)
      .def_property_readonly("inputs", &input_names, "The variables the program reads.")
      .def_property_readonly("slot_count", [](const ProgramData& d) { return d.result.checked->slot_count; })
      .def_property_readonly("warnings", &warnings_of)
      .def("canonical", [](const ProgramData& d) { return syntax::print_program(*d.result.syntax); },
           "The program in canonical form, as `revolvec fmt` prints it.")
      .def("dump", [](const ProgramData& d) { return checked::dump(*d.result.checked); },
           "The checked form, as `revolvec check --dump checked` prints it.")
      .def("compile", &compile_program, pyb::arg("opt") = "O2", pyb::arg("nonfinite") = "bound",
           pyb::arg("bound") = 1e6, "JIT-compiles the program into a Reward.")
      .def("__repr__", [](const ProgramData& d) {
        return "<revolvec.Program " + d.result.checked->name + " for " + d.result.checked->env + ">";
      });
  m.def("_check", &check, pyb::arg("program"), pyb::arg("task"), pyb::arg("schema"), pyb::arg("env"),
        pyb::arg("lint"));
  m.def("_fmt", [](const Text& program) { return syntax::print_program(parse_only(program)); });
  m.def("_diff", &diff);
  m.def("builtins", &builtins, "The language's built-in functions: name, signature, category, doc.");
}

}  // namespace rv::py
