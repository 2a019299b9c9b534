// The checked program: a reward with every name resolved and every
// expression typed. This is the form the interpreter and the code generator
// consume, so it is deliberately small and explicit:
//   - inputs are f64 slots of the environment's variable array;
//   - implicit conversions (int to float, bool never) and scalar-to-vector
//     broadcasts are explicit nodes;
//   - statement-level if/elif/else has been lowered to Select over values
//     computed on each branch (every expression is pure and total, so
//     computing both sides is the same as computing one);
//   - chained comparisons are `and`s of pairwise comparisons;
//   - a program is a list of locals in evaluation order, the components
//     (names pointing at locals), and the total (the sum of the components
//     when the source omits `total`); a `success = c` output is one more
//     component, last, named "success" and flagged, holding 1.0 or 0.0.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "compiler/builtins/builtins.h"
#include "compiler/source/source_file.h"
#include "compiler/types/type.h"

namespace rv::checked {

enum class Op : uint8_t {
  Const,       // scalar literal: fvalue, ivalue or bvalue by type
  Input,       // environment variable at `slot` (width type.width())
  Local,       // the value of locals[local]
  Neg, Not,
  Add, Sub, Mul, Div, FloorDiv, Mod, Pow,  // operands of the result's type
  And, Or,
  Lt, Le, Gt, Ge, Eq, Ne,  // scalar operands of one type; result bool
  Select,      // args: condition, then, else
  Call,        // builtin(args)
  Index,       // args[0] is a vector; element `start`
  Slice,       // args[0] is a vector; elements [start, start + type.length)
  MakeVector,  // args: float scalars
  Broadcast,   // args[0]: a float scalar repeated type.length times
  IntToFloat,
};

const char* op_name(Op op);

struct Expr;
using ExprPtr = std::unique_ptr<Expr>;

struct Expr {
  Op op = Op::Const;
  Type type;
  SourceSpan span;
  std::vector<ExprPtr> args;
  double fvalue = 0;
  int64_t ivalue = 0;
  bool bvalue = false;
  uint32_t slot = 0;   // Input
  uint32_t local = 0;  // Local
  uint32_t start = 0;  // Index, Slice
  BuiltinId builtin = BuiltinId::Exp;  // Call
};

enum class LocalKind : uint8_t {
  Let,        // a `let` the program wrote
  Component,  // a component's value
  Temporary,  // introduced by the checker (shared operand of a comparison chain)
  Branch,     // a definition on one branch of an `if`, merged into a Select
};

struct Local {
  std::string name;  // source name; branch copies get "name#k"
  LocalKind kind = LocalKind::Let;
  ExprPtr value;
  SourceSpan span;  // where it is defined
  bool read_at_compile_time = false;  // used in a constant index or slice bound
};

struct Input {
  std::string name;
  Type type;
  uint32_t slot = 0;
  SourceSpan span;
  bool used = false;
};

struct Component {
  std::string name;
  uint32_t local = 0;
  SourceSpan span;
  // The `success = c` output: always last, 1.0 or 0.0, not part of the
  // total. Engines write it as they write components.
  bool is_success = false;
};

struct Program {
  std::string name;
  std::string env;
  uint32_t slot_count = 0;  // width of the variable array the program reads
  std::vector<Input> inputs;
  std::vector<Local> locals;  // in evaluation order; a local only reads earlier ones
  std::vector<Component> components;
  ExprPtr total;              // float scalar
  bool total_is_sum = false;  // the source has no `total`
  SourceSpan total_span;
};

// Whether the program has a `success = c` output (its last component).
bool has_success_output(const Program& program);
// The number of reward terms: the components but the success output.
std::size_t term_count(const Program& program);

std::string dump(const Program& program);
std::string dump(const Expr& expr);

// Deep copies (expressions are held by unique_ptr).
ExprPtr clone(const Expr& expr);
Program clone(const Program& program);

}  // namespace rv::checked
