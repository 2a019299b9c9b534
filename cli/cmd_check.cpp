// `revolvec check FILE...`: the front end's stages on each file, then the
// diagnostics (text on stderr, or one JSON object per file on stdout).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "cli/commands.h"
#include "compiler/diagnostics/render.h"
#include "compiler/frontend.h"
#include "envs/registry.h"
#include "envs/schemas.h"

namespace rv::cli {

bool use_color(ColorMode mode, bool to_stderr) {
  if (mode != ColorMode::Auto) return mode == ColorMode::Always;
  if (std::getenv("NO_COLOR")) return false;
  const char* term = std::getenv("TERM");
  if (term && std::string(term) == "dumb") return false;
  return isatty(to_stderr ? STDERR_FILENO : STDOUT_FILENO) != 0;
}

namespace {

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::Tokens: return "tokens";
    case Stage::Syntax: return "syntax";
    case Stage::Checked: return "checked";
  }
  return "";
}

// Loads --schema FILE; prints its diagnostics and returns nullopt on failure.
std::optional<Schema> load_schema_file(const std::string& path, bool color) {
  Diagnostics diags;
  bool io_error = false;
  std::optional<SourceFile> file = load_source(path, diags, &io_error);
  std::optional<Schema> schema;
  if (file) schema = parse_schema(*file, diags);
  if (!schema) {
    std::cerr << render_text(diags.sorted(), file ? &*file : nullptr, path, {color});
  }
  return schema;
}

std::string summary(const FrontendResult& r, const std::string& file) {
  std::size_t e = r.diags.error_count(), w = r.diags.warning_count();
  std::string counts = std::to_string(e) + (e == 1 ? " error" : " errors");
  if (w > 0) counts += ", " + std::to_string(w) + (w == 1 ? " warning" : " warnings");
  if (e > 0) return file + ": " + counts;
  std::string what;
  if (r.checked) {
    bool success = checked::has_success_output(*r.checked);
    what = "reward " + r.checked->name + " for " + r.checked->env + ", " + std::to_string(checked::term_count(*r.checked)) +
           " components" + (success ? " and a success output" : "");
  }
  return file + ": ok (" + what + (w > 0 ? "; " + std::to_string(w) + (w == 1 ? " warning" : " warnings") : "") + ")";
}

}  // namespace

const SchemaLibrary& task_schemas(const std::optional<std::string>& task, std::optional<std::string>& env_override) {
  if (!task) return envs::builtin_schemas();
  std::shared_ptr<const envs::Task> t = envs::load_task(*task);  // cached: the reference stays valid
  env_override = t->name();
  return t->schemas();
}

const SchemaLibrary* task_schemas_or_report(const std::optional<std::string>& task,
                                            std::optional<std::string>& env_override) {
  try {
    return &task_schemas(task, env_override);
  } catch (const envs::TaskError& e) {
    std::cerr << e.what();
    return nullptr;
  }
}

int run_check(const CheckArgs& args) {
  bool color = use_color(args.color, true);
  std::optional<Schema> override_schema;
  if (args.schema) {
    override_schema = load_schema_file(*args.schema, color);
    if (!override_schema) return 2;
  }
  FrontendOptions options;
  options.env_override = args.env;
  options.schema_override = override_schema ? &*override_schema : nullptr;
  const SchemaLibrary* schemas = task_schemas_or_report(args.task, options.env_override);
  if (!schemas) return 2;
  if (!args.dump.empty()) {
    options.dump = [&](Stage stage, const std::string& text) {
      for (const std::string& d : args.dump) {
        if (d == stage_name(stage)) std::cout << "== " << stage_name(stage) << "\n" << text;
      }
    };
  }
  int status = 0;
  for (const std::string& file : args.files) {
    FrontendResult r = check_file(file, *schemas, options);
    std::vector<Diagnostic> diags = r.diags.sorted();
    const SourceFile* source = r.source ? &*r.source : nullptr;
    if (args.format == "json") {
      std::cout << render_json(diags, source, file) << "\n";
    } else {
      std::cerr << render_text(diags, source, file, {color});
      if (!args.quiet || !r.diags.empty()) (r.ok() ? std::cout : std::cerr) << summary(r, file) << "\n";
    }
    int file_status = r.io_error ? 2 : !r.ok() ? 1 : (args.werror && r.diags.warning_count() > 0) ? 1 : 0;
    status = std::max(status, file_status);
  }
  return status;
}

}  // namespace rv::cli
