// Printing diagnostics: the GNU/clang text form for people and editors
// (`file:line:col: error[RV1005]: message`, the source line, a caret line,
// then note/help lines) and a JSON form for programs (the evolution loop feeds
// it back to the LLM). Both print the same sorted list.
#pragma once

#include <string>
#include <vector>

#include "compiler/diagnostics/diagnostic.h"
#include "compiler/source/source_file.h"

namespace rv {

struct RenderOptions {
  bool color = false;
};

// `source` may be null (the file could not be read); then no source lines
// are shown. `default_file` names diagnostics that carry no file of their own.
std::string render_text(const std::vector<Diagnostic>& diags, const SourceFile* source,
                        const std::string& default_file, const RenderOptions& options = {});

// One JSON object: {"file", "errors", "warnings", "diagnostics": [...]}; each
// diagnostic has severity, code, message, line, column, end_line, end_column,
// source_line, notes, help and (when known) replacement.
std::string render_json(const std::vector<Diagnostic>& diags, const SourceFile* source,
                        const std::string& default_file);

}  // namespace rv
