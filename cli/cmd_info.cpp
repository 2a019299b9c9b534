// Reference commands: `explain CODE`, `envs [show NAME]`, `builtins`.
#include <fmt/format.h>

#include <iostream>

#include "cli/commands.h"
#include "compiler/builtins/builtins.h"
#include "compiler/diagnostics/codes.h"
#include "envs/schemas.h"

namespace rv::cli {

int run_explain(const std::optional<std::string>& code) {
  if (!code) {
    for (const CodeInfo& c : all_codes()) {
      std::cout << fmt::format("{}  {:7}  {}\n", c.code,
                               c.severity == Severity::Error ? "error" : "warning", c.title);
    }
    return 0;
  }
  std::string wanted = *code;
  for (char& ch : wanted) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const CodeInfo* info = find_code(wanted);
  if (!info) {
    std::cerr << "revolvec explain: unknown code `" << *code
              << "` (run `revolvec explain` for the list)\n";
    return 2;
  }
  std::cout << fmt::format("{} ({}): {}\n\n{}\n", info->code,
                           info->severity == Severity::Error ? "error" : "warning", info->title,
                           info->explanation);
  return 0;
}

int run_envs_list() {
  for (const Schema& s : envs::builtin_schemas().all()) {
    std::cout << fmt::format("{:10} {} ({} variables, {} named slices)\n", s.name, s.title,
                             s.variables.size(), s.slices.size());
  }
  return 0;
}

int run_envs_show(const std::string& name) {
  const Schema* s = envs::builtin_schemas().find(name);
  if (!s) {
    std::cerr << "revolvec envs show: unknown environment `" << name << "`\n";
    return 2;
  }
  std::cout << fmt::format("{}: {}\n\n{}\n\n", s->name, s->title, s->description);
  std::cout << fmt::format("variables ({} f64 slots):\n", s->slot_count);
  for (const SchemaVariable& v : s->variables) {
    std::cout << fmt::format("  {:24} {:11} {:10} slot {:3}  {}\n", v.name, to_string(v.type),
                             v.unit, v.slot, v.description);
  }
  if (!s->slices.empty()) std::cout << "named slices:\n";
  for (const SchemaVariable& v : s->slices) {
    std::string where = v.type.is_vector()
                            ? fmt::format("{}[{}:{}]", *v.slice_of, v.slice_start, v.slice_start + v.type.length)
                            : fmt::format("{}[{}]", *v.slice_of, v.slice_start);
    std::cout << fmt::format("  {:24} {:11} {:10} {:22} {}\n", v.name, to_string(v.type), v.unit,
                             where, v.description);
  }
  return 0;
}

int run_builtins(const std::string& format) {
  std::cout << (format == "markdown" ? builtins_markdown() : builtins_reference_card());
  return 0;
}

}  // namespace rv::cli
