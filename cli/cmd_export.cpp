// `revolvec export FILE --to numpy|torch|python [-o OUT]`: checks the
// program as `check` does (same --env/--task/--schema), then writes it out
// as one self-contained Python function (compiler/export/python_export.h).
#include <fstream>
#include <iostream>

#include "cli/commands.h"
#include "compiler/diagnostics/render.h"
#include "compiler/export/python_export.h"
#include "compiler/frontend.h"

namespace rv::cli {

namespace {

// Loads --schema FILE, printing its diagnostics on failure.
std::optional<Schema> load_export_schema(const std::string& path, bool color) {
  Diagnostics diags;
  std::optional<SourceFile> file = load_source(path, diags);
  std::optional<Schema> schema;
  if (file) schema = parse_schema(*file, diags);
  if (!schema) std::cerr << render_text(diags.sorted(), file ? &*file : nullptr, path, {color});
  return schema;
}

int write_output(const std::string& text, const std::optional<std::string>& out) {
  if (!out || *out == "-") {
    std::cout << text;
    return 0;
  }
  std::ofstream file(*out, std::ios::binary);
  file << text;
  if (!file.flush()) {
    std::cerr << "revolvec export: cannot write " << *out << "\n";
    return 2;
  }
  return 0;
}

}  // namespace

int run_export(const ExportArgs& args) {
  bool color = use_color(args.color, true);
  std::optional<PythonFlavour> flavour = parse_python_flavour(args.to);
  if (!flavour) {
    std::cerr << "revolvec export: --to must be numpy, torch or python, not '" << args.to << "'\n";
    return 2;
  }
  std::optional<Schema> override_schema;
  FrontendOptions options;
  options.lint = false;
  options.env_override = args.env;
  if (args.schema) {
    override_schema = load_export_schema(*args.schema, color);
    if (!override_schema) return 2;
    options.schema_override = &*override_schema;
  }
  const SchemaLibrary* schemas = task_schemas_or_report(args.task, options.env_override);
  if (!schemas) return 2;
  FrontendResult r = check_file(args.file, *schemas, options);
  if (!r.ok()) {
    std::cerr << render_text(r.diags.sorted(), r.source ? &*r.source : nullptr, args.file, {color});
    return r.io_error ? 2 : 1;
  }
  return write_output(export_python(*r.syntax, *r.checked, *flavour), args.out);
}

}  // namespace rv::cli
