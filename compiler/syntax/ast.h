// The syntax tree: a reward program as written, before names and types are
// resolved. It keeps what `fmt` and `diff` need (comments, blank lines, the
// spelling of number literals) and source spans for diagnostics, and nothing
// of the parser that built it: later stages never see ANTLR types.
//
// Invariants the builder guarantees (and the printer relies on): a
// Conditional's `otherwise` is a Conditional only when the source
// parenthesised it (`else if` is folded into `elif`); number texts are in
// canonical spelling; no node is deeper than kMaxTreeDepth.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "compiler/source/source_file.h"
#include "compiler/types/type.h"

namespace rv::syntax {

inline constexpr int kMaxTreeDepth = 400;

enum class UnaryOp : uint8_t { Neg, Plus, Not };
enum class BinaryOp : uint8_t { Add, Sub, Mul, Div, FloorDiv, Mod, Pow, And, Or };
enum class CompareOp : uint8_t { Lt, Le, Gt, Ge, Eq, Ne };

const char* spelling(UnaryOp op);
const char* spelling(BinaryOp op);
const char* spelling(CompareOp op);

struct Expr;
using ExprPtr = std::unique_ptr<Expr>;

struct NumberLit {
  std::string text;     // canonical spelling: "0.5", "1e-05" stays as written
  bool is_int = false;  // no '.' and no exponent
  double value = 0;     // the float value (also set for ints)
  int64_t int_value = 0;
};
struct BoolLit {
  bool value = false;
};
struct Name {
  std::string name;
};
struct Unary {
  UnaryOp op;
  ExprPtr operand;
};
struct Binary {
  BinaryOp op;
  ExprPtr lhs, rhs;
};
// `a < b <= c`: operands.size() == ops.size() + 1.
struct Compare {
  std::vector<ExprPtr> operands;
  std::vector<CompareOp> ops;
};
// `axis=1` in `norm(p, axis=1)`: the one keyword argument the language has.
struct Keyword {
  std::string name;
  SourceSpan span;  // of `name=`
  ExprPtr value;
};
struct Call {
  std::string callee;  // "exp"; "np.exp" when written with a module prefix
  SourceSpan callee_span;
  std::vector<ExprPtr> args;
  std::vector<Keyword> keywords;  // after the positional arguments
};
struct Index {
  ExprPtr base, index;
};
struct Slice {
  ExprPtr base, lo, hi;  // lo and hi may be null (`v[:3]`, `v[2:]`)
  ExprPtr step;          // `v[0:9:3]`; null for every element
};
// `lo:hi:step` as one subscript of a MatrixSubscript (nowhere else).
struct Range {
  ExprPtr lo, hi, step;  // each may be null
};
// `m[row, col]`: each subscript an index expression or a Range.
struct MatrixSubscript {
  ExprPtr base, row, col;
};
// `if c1 then v1 elif c2 then v2 else otherwise`
struct Conditional {
  std::vector<ExprPtr> conditions, values;
  ExprPtr otherwise;
};
struct VectorLit {
  std::vector<ExprPtr> elements;
};
// Placeholder for an expression the builder already reported (a malformed
// number, attribute access); the checker gives it no type and says nothing.
struct ErrorExpr {};

struct Expr {
  SourceSpan span;
  int depth = 1;  // height of this subtree (bounded by kMaxTreeDepth)
  std::variant<NumberLit, BoolLit, Name, Unary, Binary, Compare, Call, Index, Slice, Range,
               MatrixSubscript, Conditional, VectorLit, ErrorExpr>
      node;

  template <class T>
  const T* as() const { return std::get_if<T>(&node); }
};

struct Comments {
  std::vector<std::string> leading;  // full lines before the item, without '#'
  std::optional<std::string> trailing;  // on the item's last line, without '#'
  bool blank_line_before = false;
};

struct Stmt;

struct Block {
  std::vector<Stmt> statements;
  std::vector<std::string> closing_comments;  // comments before the closing brace
  SourceSpan span;
};

struct LetStmt {
  std::string name;
  SourceSpan name_span;
  ExprPtr value;
  bool from_assignment = false;  // written `x = ...` (already reported, RV0106)
};
struct ComponentStmt {
  std::string name;
  SourceSpan name_span;
  ExprPtr value;
};
struct TotalStmt {
  ExprPtr value;
};
// `success = c`: whether the task is done at this step, beside the reward.
// `success` is not a keyword: a program may still name a `let` so.
struct SuccessStmt {
  ExprPtr value;
  SourceSpan name_span;
};
// `if c1 { ... } elif c2 { ... } else { ... }`
struct IfStmt {
  std::vector<ExprPtr> conditions;
  std::vector<Block> blocks;  // one per condition
  std::optional<Block> else_block;
};

struct Stmt {
  SourceSpan span;
  std::variant<LetStmt, ComponentStmt, TotalStmt, SuccessStmt, IfStmt> node;
  Comments comments;

  template <class T>
  const T* as() const { return std::get_if<T>(&node); }
};

struct TypeName {
  std::string base;                   // "float", "int", "bool", or anything written
  std::optional<std::string> length;  // text inside [...]: "4", "5, 3"; "" for `float[]`
  SourceSpan span;
};

// The spelling of a declared type (`float[5, 3]` has base "float" and length "5, 3").
TypeName type_name(const Type& type);

struct Param {
  std::string name;
  SourceSpan name_span;
  TypeName type;
  Comments comments;
};

struct Program {
  std::vector<std::string> leading_comments;
  std::string name;
  SourceSpan name_span;
  std::string env;
  SourceSpan env_span;
  std::vector<Param> params;
  Block body;
  std::vector<std::string> trailing_comments;  // after the closing brace
  // Set when the parser recovered from syntax errors: the statements that
  // did not parse are missing, and these are the names they would define.
  bool partial = false;
  std::vector<std::string> unparsed_names;
};

// The language's keywords (`let`, `if`, `true`, ...): not usable as names.
bool is_reserved_word(std::string_view word);

// Structural equality, ignoring source spans and depths.
bool equal(const Expr& a, const Expr& b);
bool equal(const Program& a, const Program& b);

// An indented S-expression dump for `revolvec check --dump syntax`.
std::string dump(const Program& program);

// Deep copy (expressions are held by unique_ptr).
ExprPtr clone(const Expr& expr);

}  // namespace rv::syntax
