// The canonical text of a program: what `revolvec fmt` prints and what
// `revolvec diff` compares line by line. Four-space indentation, one
// statement per line, minimal parentheses (the tree's structure decides them,
// so `a + (b + c)` keeps its parentheses and `(a * b) + c` loses them),
// comments kept where they were attached. For every program p the builder
// accepts, parse(print(p)) equals p and print is idempotent.
#pragma once

#include <string>

#include "compiler/syntax/ast.h"

namespace rv::syntax {

std::string print_program(const Program& program);
std::string print_expr(const Expr& expr);

// Header parameters stay on one line while the header fits this width.
inline constexpr std::size_t kHeaderWidth = 100;

}  // namespace rv::syntax
