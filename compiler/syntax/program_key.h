// The identity of a program for "has the run seen this one?": its canonical
// text with what does not change the reward left out (comments, blank
// lines, the program's name, the order of the header's inputs). Two programs
// with the same key compute the same reward, so training the second would
// waste a training; the evolution loop keys every program it trains by it.
//
// It is deliberately syntactic: `a + b` and `b + a` have different keys.
// Proving two rewards equal in general is undecidable and not needed here:
// an LLM that echoes its parent, or proposes the same program twice, writes
// the same text up to formatting and comments.
#pragma once

#include <string>

#include "compiler/syntax/ast.h"

namespace rv::syntax {

// Takes the program by value (trees are move-only): parse a fresh one, or
// move one you are done with.
std::string program_key(Program program);

}  // namespace rv::syntax
