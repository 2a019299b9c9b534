// The table of diagnostic codes: one entry per code with its title and the
// long explanation `revolvec explain` prints. The golden tests check that
// every code here has at least one test and that every code the front end
// emits is listed, so the table, the docs and the compiler cannot drift.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "compiler/diagnostics/diagnostic.h"

namespace rv {

struct CodeInfo {
  std::string_view code;         // "RV1005"
  Severity severity;             // errors stop the program; warnings do not
  std::string_view title;        // short description
  std::string_view explanation;  // several lines, with an example and a fix
};

std::span<const CodeInfo> all_codes();
const CodeInfo* find_code(std::string_view code);

// The table as Markdown rows (docs/language.md embeds it; a test compares).
std::string codes_markdown();

}  // namespace rv
