// Source text to syntax tree. The only module that sees ANTLR: it lexes,
// parses (fast SLL first, full LL only when SLL fails), turns ANTLR's error
// callbacks into diagnostics with messages written for this language, guards
// the parser's recursion with a nesting limit, and hands the parse tree to the
// AST builder. A lexical error stops here (no syntax tree). A syntax
// error makes the parser start again one statement at a time, reporting
// each broken statement's first error; the statements that parse come back
// as a partial program (Program::partial), which the checker still checks
// so one Python habit does not hide every other mistake.
#pragma once

#include <optional>

#include "compiler/diagnostics/diagnostic.h"
#include "compiler/source/source_file.h"
#include "compiler/syntax/ast.h"

namespace rv {

// Nesting of brackets, prefix operators, conditionals and blocks allowed
// while parsing (RV0104 beyond it).
inline constexpr int kMaxNesting = 100;

std::optional<syntax::Program> parse_program(const SourceFile& source, Diagnostics& diags);

// The token stream as "line:col KIND text" lines, for `--dump tokens`.
std::string dump_tokens(const SourceFile& source);

}  // namespace rv
