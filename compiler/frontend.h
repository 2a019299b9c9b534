// The front end as a list of stages: load the text, parse it to a syntax
// tree, check it against its environment's schema, lint it. Each stage runs
// only when the previous one produced no errors; `dump` (when set) receives
// the intermediate form after each stage. This is what `revolvec check`,
// `fmt`, `diff` and (later) the evolution loop's repair step call.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "compiler/checked/checked.h"
#include "compiler/diagnostics/diagnostic.h"
#include "compiler/schema/schema.h"
#include "compiler/source/source_file.h"
#include "compiler/syntax/ast.h"

namespace rv {

enum class Stage { Tokens, Syntax, Checked };

struct FrontendOptions {
  std::optional<std::string> env_override;  // --env NAME: check against this environment
  const Schema* schema_override = nullptr;  // --schema FILE: check against this schema
  bool lint = true;
  bool check = true;  // false: stop after parsing (fmt)
  SourceLimits limits;
  std::function<void(Stage, const std::string&)> dump;  // called after each stage
};

struct FrontendResult {
  std::optional<SourceFile> source;
  std::optional<syntax::Program> syntax;
  std::optional<checked::Program> checked;
  Diagnostics diags;
  bool io_error = false;  // the file could not be read (exit code 2)

  bool ok() const { return !diags.has_errors(); }
};

FrontendResult check_file(const std::string& path, const SchemaLibrary& schemas,
                          const FrontendOptions& options = {});
FrontendResult check_text(std::string name, std::string text, const SchemaLibrary& schemas,
                          const FrontendOptions& options = {});

}  // namespace rv
