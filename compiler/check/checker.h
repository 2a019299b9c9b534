// Internal to compiler/check: the Checker class shared by the statement
// (check_program.cpp), expression (check_expr.cpp) and call (check_call.cpp)
// halves of the pass. A null checked::ExprPtr means "already reported":
// callers propagate it without adding diagnostics, so one mistake yields
// one message.
#pragma once

#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "compiler/check/check.h"

namespace rv::check_detail {

using checked::ExprPtr;
using checked::Op;

struct Binding {
  bool is_input = false;
  uint32_t index = 0;  // into inputs or locals
  Type type;
  SourceSpan span;
  bool is_component = false;
};

// A name (or the total) a block defined, for merging the branches of an if.
struct Definition {
  enum class Kind : uint8_t { Let, Component, Total };
  Kind kind = Kind::Let;
  std::string name;  // "total" for the total
  uint32_t local = 0;
  ExprPtr total;  // Kind::Total only
  Type type;
  SourceSpan span;
  bool valid = true;  // false when its value had errors
};

struct Scope {
  std::unordered_map<std::string, Binding> names;
  std::vector<Definition> defs;  // in order, lets and components and the total
  bool has_total = false;
};

class Checker {
 public:
  Checker(const syntax::Program& program, const CheckContext& context, Diagnostics& diags);
  std::optional<checked::Program> run();

 private:
  const syntax::Program& program_;
  const CheckContext& context_;
  Diagnostics& diags_;
  checked::Program out_;
  std::vector<Scope> scopes_;
  std::unordered_set<std::string> poisoned_;         // names whose definition had errors
  std::unordered_set<std::string> reported_unknown_; // report each unknown name once
  std::unordered_map<std::string, SourceSpan> defined_anywhere_;  // first definition of each name
  std::unordered_map<std::string, SourceSpan> branch_only_;       // lets stuck inside an if
  bool writes_reward_ = false;  // some statement defines a component or the total

  // ---- program and statements (check_program.cpp)
  void header();
  void param(const syntax::Param& p);
  std::optional<Type> annotated_type(const syntax::Param& p, const SchemaVariable* decl);
  void collect_definitions(const syntax::Block& block);
  void block(const syntax::Block& block);
  void statement(const syntax::Stmt& s);
  void let_stmt(const syntax::LetStmt& s);
  void component_stmt(const syntax::ComponentStmt& s);
  void total_stmt(const syntax::TotalStmt& s, SourceSpan span);
  void if_stmt(const syntax::IfStmt& s, SourceSpan span);
  Scope branch(const syntax::Block& block);
  void merge_branches(std::vector<ExprPtr>& conditions, std::vector<Scope>& branches,
                      bool has_else, SourceSpan span);
  void merge_name(const std::string& name, std::vector<ExprPtr>& conditions,
                  std::vector<Scope>& branches, bool has_else, SourceSpan span);
  ExprPtr branch_value(Definition& d, Type type);
  void report_partial(const Definition& first, const std::string& name, bool has_else,
                      SourceSpan span);
  void finish();

  // ---- scopes and locals
  const Binding* lookup(const std::string& name) const;
  bool check_unique(const std::string& name, SourceSpan span, bool quiet);
  uint32_t add_local(std::string name, checked::LocalKind kind, ExprPtr value, SourceSpan span);
  void define(const std::string& name, Definition::Kind kind, ExprPtr value, SourceSpan span,
              bool quiet_duplicate = false);
  void define_total(ExprPtr value, SourceSpan span);

  // ---- expressions (check_expr.cpp)
 public:
  ExprPtr expr(const syntax::Expr& e);

 private:
  ExprPtr name(const syntax::Name& n, SourceSpan span);
  void unknown_name(const std::string& name, SourceSpan span);
  ExprPtr unary(const syntax::Unary& u, SourceSpan span);
  ExprPtr binary(const syntax::Binary& b, SourceSpan span);
  ExprPtr arithmetic(syntax::BinaryOp op, ExprPtr lhs, ExprPtr rhs, const syntax::Binary& b,
                     SourceSpan span);
  ExprPtr logical(syntax::BinaryOp op, ExprPtr lhs, ExprPtr rhs, const syntax::Binary& b,
                  SourceSpan span);
  ExprPtr compare(const syntax::Compare& c, SourceSpan span);
  ExprPtr compare_pair(syntax::CompareOp op, ExprPtr lhs, ExprPtr rhs, SourceSpan lspan,
                       SourceSpan rspan);
  ExprPtr conditional(const syntax::Conditional& c, SourceSpan span);
  ExprPtr condition(const syntax::Expr& e, const char* what);
  ExprPtr index(const syntax::Index& x, SourceSpan span);
  ExprPtr slice(const syntax::Slice& s, SourceSpan span);
  ExprPtr strided(ExprPtr base, int64_t a, int64_t b, int64_t step, SourceSpan span);
  ExprPtr vector_literal(const syntax::VectorLit& v, SourceSpan span);
  std::optional<int64_t> constant_index(const syntax::Expr& e, const char* what);
  std::optional<int64_t> const_int(const checked::Expr& e, int depth = 0) const;
  void mark_compile_time_reads(const checked::Expr& e);
  ExprPtr shared_operand(ExprPtr e);

  // ---- calls (check_call.cpp)
  ExprPtr call(const syntax::Call& c, SourceSpan span);
  void unknown_function(const syntax::Call& c);
  ExprPtr apply(const Builtin& b, std::vector<ExprPtr> args, const syntax::Call& c,
                SourceSpan span);
  ExprPtr elementwise(const Builtin& b, std::vector<ExprPtr> args, const syntax::Call& c,
                      SourceSpan span);
  ExprPtr convert(const Builtin& b, ExprPtr arg, const syntax::Call& c, SourceSpan span);
  // check_geometry.cpp: the geometry built-ins, written out in element
  // operations so that every engine runs them as it runs the rest.
  ExprPtr geometry(const Builtin& b, std::vector<ExprPtr> args, const syntax::Call& c, SourceSpan span);
  bool geometry_lengths(const Builtin& b, const std::vector<ExprPtr>& args, const syntax::Call& c);
  ExprPtr quat_rotate(const checked::Expr& q, const checked::Expr& v, SourceSpan span);
  ExprPtr vector_call(const Builtin& b, std::vector<ExprPtr> args, const syntax::Call& c,
                      SourceSpan span);
};

// ---- typed-node helpers (check_expr.cpp)
ExprPtr make_node(Op op, Type type, SourceSpan span, std::vector<ExprPtr> args = {});
ExprPtr make_float(double value, SourceSpan span);
// A copy of a leaf (Const, Input or Local) node.
ExprPtr clone_leaf(const checked::Expr& e);
ExprPtr to_float(ExprPtr e);
// Converts `e` to `target` (int to float, scalar to float[N]); e must fit.
ExprPtr coerce(ExprPtr e, Type target);
// The common type of two branches or operands, if there is one.
std::optional<Type> unify(Type a, Type b);

}  // namespace rv::check_detail
