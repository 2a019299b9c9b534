// Parse tree (ANTLR contexts) to syntax tree. Internal to compiler/parse:
// nothing outside this folder includes ANTLR headers.
//
// Besides copying structure, the builder attaches comments to statements,
// canonicalises number spelling, folds `else if` into elif, reports the
// error productions of the grammar (Python assignment, `return`,
// `x if c else y`, `&&`, `^`, attribute access, malformed numbers) and bounds
// the depth of every expression tree.
#pragma once

#include "RewardParser.h"
#include "antlr4-runtime.h"
#include "compiler/diagnostics/diagnostic.h"
#include "compiler/syntax/ast.h"

namespace rv {

// Thrown when an expression tree would exceed syntax::kMaxTreeDepth; the
// parse driver turns it into RV0104.
struct TreeTooDeep {
  SourceSpan span;
};

syntax::Program build_syntax_tree(rvgen::RewardParser::ProgramContext* tree,
                                  antlr4::CommonTokenStream& tokens, Diagnostics& diags);

}  // namespace rv
