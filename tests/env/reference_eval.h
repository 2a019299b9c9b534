// A small tree-walking evaluator of checked reward programs, for the tests
// only: it covers the operations and built-ins the expert rewards use, so
// envs/<name>/expert.rv can be run on recorded variables and compared with
// the environments' C++ expert rewards before the JIT exists. Anything else
// throws std::logic_error. The production interpreter and JIT live in
// runtime/ (a later issue) and are not this.
#pragma once

#include <span>
#include <string>

#include "compiler/checked/checked.h"

namespace rv::test {

// Checks `text` against the shipped schemas; throws std::logic_error with
// the diagnostics when it does not check.
checked::Program check_program(const std::string& name, const std::string& text);

// The program's total on one variable array.
double evaluate(const checked::Program& program, std::span<const double> variables);

}  // namespace rv::test
