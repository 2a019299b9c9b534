// Internal to compiler/check: the Checker class shared by the statement
// (check_program.cpp), expression (check_expr.cpp) and call (check_call.cpp)
// halves of the pass. A null checked::ExprPtr means "already reported":
// callers propagate it without adding diagnostics, so one mistake yields
// one message.
#pragma once

#include <functional>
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
  ExprPtr success_;             // the `success = c` value, a bool
  std::optional<SourceSpan> success_span_;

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
  void success_stmt(const syntax::SuccessStmt& s);
  void attach_success();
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
  ExprPtr vector_literal(const syntax::VectorLit& v, SourceSpan span);
  std::optional<int64_t> constant_index(const syntax::Expr& e, const char* what);
  // RV2008 unless `v` is an int known at compile time.
  std::optional<int64_t> constant_value(const checked::Expr& v, SourceSpan span, const char* what);
  std::optional<int64_t> const_int(const checked::Expr& e, int depth = 0) const;
  void mark_compile_time_reads(const checked::Expr& e);
  ExprPtr shared_operand(ExprPtr e);

  // ---- matrices and masks (check_shape.cpp)
  ExprPtr broadcast_to(ExprPtr e, Type target);
  ExprPtr each_element(Type shape, std::vector<ExprPtr> operands, SourceSpan span,
                       const std::function<ExprPtr(std::vector<ExprPtr>)>& f);
  ExprPtr compare_elements(Op op, ExprPtr lhs, ExprPtr rhs, SourceSpan lspan, SourceSpan rspan, const char* sym);
  ExprPtr logical_elements(bool is_and, ExprPtr lhs, ExprPtr rhs, SourceSpan span);
  ExprPtr not_elements(ExprPtr m, SourceSpan span);
  std::optional<std::vector<uint32_t>> range_indices(const syntax::Expr* lo, const syntax::Expr* hi,
                                                     const syntax::Expr* step, Type base, int64_t n,
                                                     SourceSpan span);
  std::optional<uint32_t> index_in(const syntax::Expr& index, Type base, int64_t n, const char* what);
  // `i` counted from the end when negative; RV2007 outside 0..n-1.
  std::optional<uint32_t> in_bounds(int64_t i, Type base, int64_t n, const char* what, SourceSpan span);
  ExprPtr gather(ExprPtr base, const std::vector<uint32_t>& picks, Type type, SourceSpan span);
  ExprPtr element_value(ExprPtr base, uint32_t k, SourceSpan span);
  ExprPtr index_value(ExprPtr base, const syntax::Expr& index, SourceSpan span);
  ExprPtr slice_value(ExprPtr base, const syntax::Expr* lo, const syntax::Expr* hi, const syntax::Expr* step,
                      SourceSpan span);
  std::optional<std::vector<uint32_t>> axis_picks(const syntax::Expr& sub, Type base, int64_t n,
                                                  const char* what, bool& single);
  ExprPtr matrix_subscript(const syntax::MatrixSubscript& m, SourceSpan span);
  ExprPtr vector_with_two_subscripts(ExprPtr base, const syntax::MatrixSubscript& m, SourceSpan span);
  ExprPtr nested_literal(std::vector<ExprPtr> elements, const syntax::VectorLit& v, SourceSpan span);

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
  ExprPtr transform(std::vector<ExprPtr> args, const syntax::Call& c, SourceSpan span);
  // check_array.cpp: masks, arrays and reductions along an axis.
  std::optional<uint32_t> axis_of(const Builtin& b, const checked::Expr& arg, const syntax::Call& c);
  ExprPtr reduce_axis(const Builtin& b, ExprPtr m, uint32_t axis, SourceSpan span);
  ExprPtr mask_call(const Builtin& b, std::vector<ExprPtr> args, const syntax::Call& c, SourceSpan span);
  ExprPtr where(std::vector<ExprPtr> args, const syntax::Call& c, SourceSpan span);
  ExprPtr array_call(const Builtin& b, std::vector<ExprPtr> args, const syntax::Call& c, SourceSpan span);
  ExprPtr arg_extreme(ExprPtr v, bool smallest, SourceSpan span);
  ExprPtr with_element(std::vector<ExprPtr> args, const syntax::Call& c, SourceSpan span);
  ExprPtr reshaped(std::vector<ExprPtr> args, const syntax::Call& c);
};

// ---- typed-node helpers (check_expr.cpp)
ExprPtr make_node(Op op, Type type, SourceSpan span, std::vector<ExprPtr> args = {});
ExprPtr make_float(double value, SourceSpan span);
// A copy of a leaf (Const, Input or Local) node.
ExprPtr clone_leaf(const checked::Expr& e);

// Builds typed nodes at one source span, for the passes that write a
// built-in out in element operations (geometry, matrices, masks).
class NodeBuilder {
 public:
  explicit NodeBuilder(SourceSpan span) : span_(span) {}

  ExprPtr at(const checked::Expr& v, uint32_t i) const {
    ExprPtr e = make_node(Op::Index, Type::float_(), span_, one(clone_leaf(v)));
    e->start = i;
    return e;
  }
  ExprPtr bin(Op op, ExprPtr a, ExprPtr b) const {
    Type t = (a->type.is_vector() ? a->type : b->type).as_mask(false);
    std::vector<ExprPtr> args;
    args.push_back(std::move(a));
    args.push_back(std::move(b));
    return make_node(op, t, span_, std::move(args));
  }
  ExprPtr call(BuiltinId id, Type t, std::vector<ExprPtr> args) const {
    ExprPtr e = make_node(Op::Call, t, span_, std::move(args));
    e->builtin = id;
    return e;
  }
  ExprPtr num(double v) const { return make_float(v, span_); }
  ExprPtr vec(std::vector<ExprPtr> elements) const {
    Type t = Type::vector(static_cast<uint32_t>(elements.size()));
    return make_node(Op::MakeVector, t, span_, std::move(elements));
  }
  ExprPtr broadcast(ExprPtr scalar, uint32_t n) const {
    return make_node(Op::Broadcast, Type::vector(n), span_, one(std::move(scalar)));
  }
  static std::vector<ExprPtr> one(ExprPtr a) {
    std::vector<ExprPtr> v;
    v.push_back(std::move(a));
    return v;
  }
  static std::vector<ExprPtr> two(ExprPtr a, ExprPtr b) {
    std::vector<ExprPtr> v;
    v.push_back(std::move(a));
    v.push_back(std::move(b));
    return v;
  }

 private:
  SourceSpan span_;
};


// ---- shapes (check_shape.cpp)
// The shape two operands combine to (numbers; a scalar with a scalar has none).
std::optional<Type> broadcast_shape(Type a, Type b);
std::string shape_mismatch(const char* what, Type a, Type b);
extern const char* kShapeNote;
ExprPtr element_of(const checked::Expr& leaf, Type target, uint32_t k, SourceSpan span);
ExprPtr mask_element(ExprPtr b);  // a bool as 1.0 or 0.0
ExprPtr truth_of(ExprPtr element);  // a mask element as a bool

// ---- more typed-node helpers (check_expr.cpp)
ExprPtr to_float(ExprPtr e);
// Converts `e` to `target` (int to float, scalar to float[N]); e must fit.
ExprPtr coerce(ExprPtr e, Type target);
// The common type of two branches or operands, if there is one.
std::optional<Type> unify(Type a, Type b);

}  // namespace rv::check_detail
