// Random well-typed reward programs for a schema.
//
// Used to test the compiler differentially (JIT against the interpreter on
// thousands of programs nobody wrote by hand) and, later, as the source of
// fresh material for the offline evolution operators. Generation is
// type-directed: every expression is built for a wanted type from the
// names in scope, so every program checks without errors (a test holds the
// generator to that). The programs use every built-in, vectors and slices,
// int arithmetic, chained comparisons, conditionals and statement-level if;
// literals include zero, huge and tiny values, so evaluation meets inf, NaN
// and subnormals.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "compiler/schema/schema.h"
#include "compiler/syntax/ast.h"

namespace rv {

struct GeneratorOptions {
  int max_depth = 4;       // expression nesting
  int max_inputs = 5;      // inputs taken from the schema
  int max_lets = 5;
  int max_components = 4;
  int max_literal_vector = 4;  // longest vector literal
  double if_statement_probability = 0.3;
  double explicit_total_probability = 0.5;
  // The unary and binary math functions to draw from (names as in the
  // language); empty: all of them. A test narrows them to the functions a
  // code path handles itself, e.g. the batch entry's written-out exp.
  std::vector<std::string> unary_math;
  std::vector<std::string> binary_math;
  // Draw the geometry built-ins too (normalize, cross, angle_between and
  // the quaternion functions), and strided slices.
  bool geometry = true;
  // Draw matrices (reshape, literals, subscripts, row broadcasting, axis
  // reductions, quat_to_matrix, transform) and masks (elementwise
  // comparisons, and/or/not, any, all, count, where), argmin, argmax and
  // with_element, and a `success = c` output.
  bool arrays = true;
};

syntax::Program random_program(const Schema& schema, uint64_t seed,
                               const GeneratorOptions& options = {});

}  // namespace rv
