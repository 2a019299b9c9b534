// Expressions of the checker: names, operators, conditionals, subscripts
// and vector literals, with the language's conversion rules (int promotes to
// float, scalars broadcast over vectors, bool never converts silently).
#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "compiler/check/checker.h"
#include "compiler/support/text.h"

namespace rv::check_detail {

// ------------------------------------------------------------------ helpers

ExprPtr make_node(Op op, Type type, SourceSpan span, std::vector<ExprPtr> args) {
  auto e = std::make_unique<checked::Expr>();
  e->op = op;
  e->type = type;
  e->span = span;
  e->args = std::move(args);
  return e;
}

ExprPtr make_float(double value, SourceSpan span) {
  ExprPtr e = make_node(Op::Const, Type::float_(), span);
  e->fvalue = value;
  return e;
}

ExprPtr clone_leaf(const checked::Expr& e) {
  ExprPtr c = make_node(e.op, e.type, e.span);
  c->fvalue = e.fvalue;
  c->ivalue = e.ivalue;
  c->bvalue = e.bvalue;
  c->slot = e.slot;
  c->local = e.local;
  return c;
}

namespace {

std::vector<ExprPtr> one(ExprPtr a) {
  std::vector<ExprPtr> v;
  v.push_back(std::move(a));
  return v;
}

std::vector<ExprPtr> two(ExprPtr a, ExprPtr b) {
  std::vector<ExprPtr> v;
  v.push_back(std::move(a));
  v.push_back(std::move(b));
  return v;
}

}  // namespace

ExprPtr to_float(ExprPtr e) {
  if (e->type.kind != ScalarKind::Int) return e;
  SourceSpan span = e->span;
  return make_node(Op::IntToFloat, Type::float_(), span, one(std::move(e)));
}

ExprPtr coerce(ExprPtr e, Type target) {
  if (e->type == target) return e;
  e = to_float(std::move(e));
  if (target.is_vector() && e->type.is_scalar()) {
    SourceSpan span = e->span;
    return make_node(Op::Broadcast, target, span, one(std::move(e)));
  }
  return e;
}

std::optional<Type> unify(Type a, Type b) {
  if (a == b) return a;
  if (a.kind == ScalarKind::Bool || b.kind == ScalarKind::Bool || a.mask || b.mask) return std::nullopt;
  if (a.is_vector() && b.is_vector()) return std::nullopt;
  if (a.is_vector()) return a;
  if (b.is_vector()) return b;
  return Type::float_();  // int and float
}

// ------------------------------------------------------------------ dispatch

ExprPtr Checker::expr(const syntax::Expr& e) {
  using namespace syntax;
  SourceSpan span = e.span;
  if (const auto* n = e.as<NumberLit>()) {
    ExprPtr c = make_node(Op::Const, n->is_int ? Type::int_() : Type::float_(), span);
    c->fvalue = n->value;
    c->ivalue = n->int_value;
    return c;
  }
  if (const auto* b = e.as<BoolLit>()) {
    ExprPtr c = make_node(Op::Const, Type::bool_(), span);
    c->bvalue = b->value;
    return c;
  }
  if (const auto* n = e.as<Name>()) return name(*n, span);
  if (const auto* u = e.as<Unary>()) return unary(*u, span);
  if (const auto* b = e.as<Binary>()) return binary(*b, span);
  if (const auto* c = e.as<Compare>()) return compare(*c, span);
  if (const auto* c = e.as<Call>()) return call(*c, span);
  if (const auto* x = e.as<Index>()) return index(*x, span);
  if (const auto* s = e.as<Slice>()) return slice(*s, span);
  if (const auto* m = e.as<MatrixSubscript>()) return matrix_subscript(*m, span);
  if (const auto* c = e.as<Conditional>()) return conditional(*c, span);
  if (const auto* v = e.as<VectorLit>()) return vector_literal(*v, span);
  return nullptr;  // ErrorExpr: reported by the builder
}

// ------------------------------------------------------------------ names

ExprPtr Checker::name(const syntax::Name& n, SourceSpan span) {
  if (const Binding* b = lookup(n.name)) {
    if (b->is_input) {
      checked::Input& in = out_.inputs[b->index];
      in.used = true;
      ExprPtr e = make_node(Op::Input, in.type, span);
      e->slot = in.slot;
      return e;
    }
    ExprPtr e = make_node(Op::Local, b->type, span);
    e->local = b->index;
    return e;
  }
  if (poisoned_.count(n.name) == 0) unknown_name(n.name, span);
  return nullptr;
}

void Checker::unknown_name(const std::string& name, SourceSpan span) {
  if (!reported_unknown_.insert(name).second) return;
  if (!find_builtins(name).empty()) {
    diags_.error("RV1013", span, "`" + name + "` is a function, not a value")
        .help("call it: `" + name + "(...)`");
    return;
  }
  const Schema* schema = context_.schema;
  if (const SchemaVariable* decl = schema ? schema->find(name) : nullptr) {
    diags_.error("RV1005", span, "`" + name + "` is not an input of this program")
        .help("add `" + name + ": " + to_string(decl->type) + "` to the inputs of `reward " +
              program_.name + " for " + program_.env + "(...)`");
    return;
  }
  if (auto it = branch_only_.find(name); it != branch_only_.end()) {
    diags_.error("RV1010", span, "`" + name + "` is defined on some branches of an `if` only")
        .note(fmt::format("the `if` on line {} does not define it on every branch (or has no "
                          "`else`)", it->second.line))
        .help("define `" + name + "` on every branch, including an `else`");
    return;
  }
  if (auto it = defined_anywhere_.find(name); it != defined_anywhere_.end()) {
    diags_.error("RV1005", span, "`" + name + "` is used before it is defined")
        .note(fmt::format("`{}` is defined on line {}", name, it->second.line))
        .help("move the definition above its first use");
    return;
  }
  std::vector<std::string> candidates;
  for (const Scope& s : scopes_) {
    for (const auto& [n, b] : s.names) candidates.push_back(n);
  }
  std::sort(candidates.begin(), candidates.end());
  if (schema) {
    for (const std::string& n : schema->names()) candidates.push_back(n);
  }
  Diagnostic& d = diags_.error("RV1005", span, "unknown name `" + name + "`");
  std::vector<std::string> near = nearest_names(name, candidates);
  if (!near.empty()) d.suggest(near[0], "did you mean " + quoted_list(near) + "?");
}

// ------------------------------------------------------------------ operators

ExprPtr Checker::unary(const syntax::Unary& u, SourceSpan span) {
  ExprPtr operand = expr(*u.operand);
  if (!operand) return nullptr;
  if (u.op == syntax::UnaryOp::Not) {
    if (operand->type.is_mask()) return not_elements(std::move(operand), span);
    if (!operand->type.is_bool()) {
      diags_.error("RV2004", u.operand->span,
                   "operand of `not` is a " + to_string(operand->type) + ", not a bool");
      return nullptr;
    }
    return make_node(Op::Not, Type::bool_(), span, one(std::move(operand)));
  }
  if (!operand->type.is_numeric()) {
    diags_.error("RV2001", u.operand->span,
                 std::string("`") + syntax::spelling(u.op) + "` needs a number, found " + to_string(operand->type))
        .help("convert with `float(...)`");
    return nullptr;
  }
  if (u.op == syntax::UnaryOp::Plus) return operand;
  Type t = operand->type;
  return make_node(Op::Neg, t, span, one(std::move(operand)));
}

ExprPtr Checker::binary(const syntax::Binary& b, SourceSpan span) {
  ExprPtr lhs = expr(*b.lhs);
  ExprPtr rhs = expr(*b.rhs);
  if (!lhs || !rhs) {
    // The failed side is reported; the other side can still be wrong on its own.
    const ExprPtr& ok_side = lhs ? lhs : rhs;
    const syntax::Expr& src = lhs ? *b.lhs : *b.rhs;
    bool logical_op = b.op == syntax::BinaryOp::And || b.op == syntax::BinaryOp::Or;
    if (ok_side && !logical_op && !ok_side->type.is_numeric()) {
      diags_.error("RV2001", src.span,
                   std::string("`") + syntax::spelling(b.op) + "` needs numbers, found bool")
          .help("convert with `float(...)`, or write `if ... then 1.0 else 0.0`");
    }
    return nullptr;
  }
  if (b.op == syntax::BinaryOp::And || b.op == syntax::BinaryOp::Or) {
    return logical(b.op, std::move(lhs), std::move(rhs), b, span);
  }
  return arithmetic(b.op, std::move(lhs), std::move(rhs), b, span);
}

namespace {

Op arithmetic_op(syntax::BinaryOp op) {
  switch (op) {
    case syntax::BinaryOp::Add: return Op::Add;
    case syntax::BinaryOp::Sub: return Op::Sub;
    case syntax::BinaryOp::Mul: return Op::Mul;
    case syntax::BinaryOp::Div: return Op::Div;
    case syntax::BinaryOp::FloorDiv: return Op::FloorDiv;
    case syntax::BinaryOp::Mod: return Op::Mod;
    default: return Op::Pow;
  }
}

}  // namespace

ExprPtr Checker::arithmetic(syntax::BinaryOp op, ExprPtr lhs, ExprPtr rhs,
                            const syntax::Binary& b, SourceSpan span) {
  const char* sym = syntax::spelling(op);
  for (auto [side, src] : {std::pair{lhs.get(), b.lhs.get()}, std::pair{rhs.get(), b.rhs.get()}}) {
    if (!side->type.is_numeric()) {
      diags_.error("RV2001", src->span, std::string("`") + sym + "` needs numbers, found " + to_string(side->type))
          .help(side->type.is_mask() ? "`float(m)` gives a mask's elements as 1.0 and 0.0; `count(m)` counts the true ones"
                                     : "convert with `float(...)`, or write `if ... then 1.0 else 0.0`");
      return nullptr;
    }
  }
  Type lt = lhs->type, rt = rhs->type;
  Type result;
  if (lt.is_vector() || rt.is_vector()) {
    std::optional<Type> shape = broadcast_shape(lt, rt);
    if (!shape) {
      Diagnostic& d = diags_.error("RV2006", span, shape_mismatch(fmt::format("`{}`", sym).c_str(), lt, rt));
      if (lt.is_matrix() || rt.is_matrix()) d.note(kShapeNote);
      return nullptr;
    }
    result = *shape;
    lhs = broadcast_to(std::move(lhs), result);
    rhs = broadcast_to(std::move(rhs), result);
  } else if (lt.kind == ScalarKind::Int && rt.kind == ScalarKind::Int &&
             op != syntax::BinaryOp::Div && op != syntax::BinaryOp::Pow) {
    result = Type::int_();
  } else {
    result = Type::float_();
  }
  lhs = coerce(std::move(lhs), result);
  rhs = coerce(std::move(rhs), result);
  return make_node(arithmetic_op(op), result, span, two(std::move(lhs), std::move(rhs)));
}

ExprPtr Checker::logical(syntax::BinaryOp op, ExprPtr lhs, ExprPtr rhs, const syntax::Binary& b,
                         SourceSpan span) {
  const char* sym = syntax::spelling(op);
  if ((lhs->type.is_mask() || rhs->type.is_mask()) && (lhs->type.is_mask() || lhs->type.is_bool()) &&
      (rhs->type.is_mask() || rhs->type.is_bool())) {
    return logical_elements(op == syntax::BinaryOp::And, std::move(lhs), std::move(rhs), span);
  }
  for (auto [side, src] : {std::pair{lhs.get(), b.lhs.get()}, std::pair{rhs.get(), b.rhs.get()}}) {
    if (!side->type.is_bool() && !side->type.is_mask()) {
      diags_.error("RV2004", src->span,
                   std::string("operand of `") + sym + "` is a " + to_string(side->type) +
                       ", not a bool")
          .help("numbers have no truth value; compare explicitly, e.g. `x > 0.0`");
      return nullptr;
    }
  }
  return make_node(op == syntax::BinaryOp::And ? Op::And : Op::Or, Type::bool_(), span,
                   two(std::move(lhs), std::move(rhs)));
}

// An operand used twice (the middle of `a < b < c`, an if's condition) is
// computed once: non-trivial ones are bound to a temporary local.
ExprPtr Checker::shared_operand(ExprPtr e) {
  if (e->op == Op::Const || e->op == Op::Input || e->op == Op::Local) return e;
  Type type = e->type;
  SourceSpan span = e->span;
  uint32_t local = add_local("%tmp" + std::to_string(out_.locals.size()),
                             checked::LocalKind::Temporary, std::move(e), span);
  ExprPtr ref = make_node(Op::Local, type, span);
  ref->local = local;
  return ref;
}

ExprPtr Checker::compare(const syntax::Compare& c, SourceSpan span) {
  std::vector<ExprPtr> operands;
  bool ok = true;
  for (const syntax::ExprPtr& o : c.operands) {
    operands.push_back(expr(*o));
    ok &= operands.back() != nullptr;
  }
  if (!ok) return nullptr;
  for (std::size_t i = 1; i + 1 < operands.size(); ++i) {
    operands[i] = shared_operand(std::move(operands[i]));
  }
  ExprPtr chain;
  for (std::size_t i = 0; i < c.ops.size(); ++i) {
    ExprPtr lhs = i == 0 ? std::move(operands[0]) : clone_leaf(*operands[i]);
    ExprPtr rhs = i + 1 < c.ops.size() ? clone_leaf(*operands[i + 1]) : std::move(operands[i + 1]);
    ExprPtr pair = compare_pair(c.ops[i], std::move(lhs), std::move(rhs), c.operands[i]->span,
                                c.operands[i + 1]->span);
    if (!pair) return nullptr;
    if (!chain) {
      chain = std::move(pair);
    } else if (chain->type.is_mask() || pair->type.is_mask()) {
      chain = logical_elements(true, std::move(chain), std::move(pair), span);
      if (!chain) return nullptr;
    } else {
      chain = make_node(Op::And, Type::bool_(), span, two(std::move(chain), std::move(pair)));
    }
  }
  return chain;
}

ExprPtr Checker::compare_pair(syntax::CompareOp op, ExprPtr lhs, ExprPtr rhs, SourceSpan lspan,
                              SourceSpan rspan) {
  const char* sym = syntax::spelling(op);
  Op o = Op::Ne;
  switch (op) {
    case syntax::CompareOp::Lt: o = Op::Lt; break;
    case syntax::CompareOp::Le: o = Op::Le; break;
    case syntax::CompareOp::Gt: o = Op::Gt; break;
    case syntax::CompareOp::Ge: o = Op::Ge; break;
    case syntax::CompareOp::Eq: o = Op::Eq; break;
    case syntax::CompareOp::Ne: o = Op::Ne; break;
  }
  if (lhs->type.is_vector() || rhs->type.is_vector()) {
    return compare_elements(o, std::move(lhs), std::move(rhs), lspan, rspan, sym);
  }
  bool equality = op == syntax::CompareOp::Eq || op == syntax::CompareOp::Ne;
  bool lb = lhs->type.is_bool(), rb = rhs->type.is_bool();
  if ((lb || rb) && !(equality && lb && rb)) {
    SourceSpan where = lb ? lspan : rspan;
    diags_.error("RV2001", where,
                 equality ? std::string("`") + sym + "` compares a bool with a number"
                          : std::string("`") + sym + "` cannot order bools")
        .help("bools are compared only with `==` and `!=` to other bools");
    return nullptr;
  }
  if (!lb) {
    std::optional<Type> t = unify(lhs->type, rhs->type);
    lhs = coerce(std::move(lhs), *t);
    rhs = coerce(std::move(rhs), *t);
  }
  return make_node(o, Type::bool_(), SourceSpan::cover(lspan, rspan),
                   two(std::move(lhs), std::move(rhs)));
}

// ------------------------------------------------------------------ conditionals

ExprPtr Checker::condition(const syntax::Expr& e, const char* what) {
  ExprPtr c = expr(e);
  if (c && !c->type.is_bool()) {
    diags_.error("RV2004", e.span,
                 std::string("condition of ") + what + " is a " + to_string(c->type) +
                     ", not a bool")
        .help(c->type.is_mask() ? "a mask holds one truth value per element: reduce it with `any(...)` or "
                                  "`all(...)`, or choose per element with `where(m, a, b)`"
                                : "numbers have no truth value; compare explicitly, e.g. `x > 0.0`");
    return nullptr;
  }
  return c;
}

ExprPtr Checker::conditional(const syntax::Conditional& c, SourceSpan span) {
  std::vector<ExprPtr> conds, values;
  bool ok = true;
  for (std::size_t i = 0; i < c.conditions.size(); ++i) {
    conds.push_back(condition(*c.conditions[i], "`if`"));
    values.push_back(expr(*c.values[i]));
    ok &= conds.back() && values.back();
  }
  ExprPtr otherwise = expr(*c.otherwise);
  if (!ok || !otherwise) return nullptr;
  std::optional<Type> type = otherwise->type;
  for (const ExprPtr& v : values) {
    if (type) type = unify(*type, v->type);
  }
  if (!type) {
    std::vector<std::string> types;
    for (const ExprPtr& v : values) types.push_back(to_string(v->type));
    types.push_back(to_string(otherwise->type));
    diags_.error("RV2005", span, "the branches of this conditional have different types")
        .note("types: " + quoted_list(types, "and"));
    return nullptr;
  }
  ExprPtr acc = coerce(std::move(otherwise), *type);
  for (std::size_t i = conds.size(); i-- > 0;) {
    std::vector<ExprPtr> args;
    args.push_back(std::move(conds[i]));
    args.push_back(coerce(std::move(values[i]), *type));
    args.push_back(std::move(acc));
    acc = make_node(Op::Select, *type, span, std::move(args));
  }
  return acc;
}

// ------------------------------------------------------------------ subscripts

std::optional<int64_t> Checker::const_int(const checked::Expr& e, int depth) const {
  if (depth > 64 || e.type != Type::int_()) return std::nullopt;
  switch (e.op) {
    case Op::Const: return e.ivalue;
    case Op::Local: {
      const checked::Local& l = out_.locals[e.local];
      if (!l.value) return std::nullopt;
      return const_int(*l.value, depth + 1);
    }
    case Op::Neg: {
      auto v = const_int(*e.args[0], depth + 1);
      if (!v || *v == std::numeric_limits<int64_t>::min()) return std::nullopt;
      return -*v;
    }
    case Op::Add: case Op::Sub: case Op::Mul: case Op::FloorDiv: case Op::Mod: break;
    default: return std::nullopt;
  }
  auto a = const_int(*e.args[0], depth + 1);
  auto b = const_int(*e.args[1], depth + 1);
  if (!a || !b) return std::nullopt;
  int64_t r = 0;
  switch (e.op) {
    case Op::Add: if (__builtin_add_overflow(*a, *b, &r)) return std::nullopt; return r;
    case Op::Sub: if (__builtin_sub_overflow(*a, *b, &r)) return std::nullopt; return r;
    case Op::Mul: if (__builtin_mul_overflow(*a, *b, &r)) return std::nullopt; return r;
    default: break;
  }
  if (*b == 0 || (*a == std::numeric_limits<int64_t>::min() && *b == -1)) return std::nullopt;
  int64_t q = *a / *b, m = *a % *b;
  if (m != 0 && ((m < 0) != (*b < 0))) {
    --q;
    m += *b;
  }
  return e.op == Op::FloorDiv ? q : m;
}

// Locals folded into a constant index leave no Local node behind; record the
// read so the unused-`let` lint does not report them.
void Checker::mark_compile_time_reads(const checked::Expr& e) {
  if (e.op == Op::Local) {
    checked::Local& l = out_.locals[e.local];
    l.read_at_compile_time = true;
    if (l.value) mark_compile_time_reads(*l.value);
  }
  for (const ExprPtr& a : e.args) mark_compile_time_reads(*a);
}

std::optional<int64_t> Checker::constant_index(const syntax::Expr& e, const char* what) {
  ExprPtr v = expr(e);
  if (!v) return std::nullopt;
  return constant_value(*v, e.span, what);
}

std::optional<int64_t> Checker::constant_value(const checked::Expr& v, SourceSpan span, const char* what) {
  std::optional<int64_t> c = const_int(v);
  if (c) mark_compile_time_reads(v);  // a constant reads at most 64 locals deep
  if (!c) {
    Diagnostic& d = diags_.error("RV2008", span, std::string(what) + " must be a constant integer");
    if (v.type != Type::int_()) {
      d.note("this is a " + to_string(v.type));
    } else {
      d.note("its value is not known when the program is compiled");
    }
  }
  return c;
}

ExprPtr Checker::index(const syntax::Index& x, SourceSpan span) {
  ExprPtr base = expr(*x.base);
  if (!base) {
    constant_index(*x.index, "an index");  // reported on its own if it is wrong too
    return nullptr;
  }
  if (!base->type.is_vector()) {
    constant_index(*x.index, "an index");
    diags_.error("RV2009", x.base->span,
                 "only vectors can be indexed; this is a " + to_string(base->type));
    return nullptr;
  }
  return index_value(std::move(base), *x.index, span);
}

ExprPtr Checker::slice(const syntax::Slice& s, SourceSpan span) {
  ExprPtr base = expr(*s.base);
  if (!base) return nullptr;
  if (!base->type.is_vector()) {
    diags_.error("RV2009", s.base->span,
                 "only vectors can be sliced; this is a " + to_string(base->type));
    return nullptr;
  }
  return slice_value(std::move(base), s.lo.get(), s.hi.get(), s.step.get(), span);
}

ExprPtr Checker::vector_literal(const syntax::VectorLit& v, SourceSpan span) {
  if (v.elements.empty()) {
    diags_.error("RV2013", span, "a vector literal needs at least one element");
    return nullptr;
  }
  if (v.elements.size() > kMaxVectorLength) {
    diags_.error("RV2013", span, fmt::format("a vector literal has at most {} elements",
                                             kMaxVectorLength));
    return nullptr;
  }
  std::vector<ExprPtr> elements;
  bool ok = true;
  for (const syntax::ExprPtr& el : v.elements) {
    ExprPtr e = expr(*el);
    ok &= e != nullptr;
    if (e) elements.push_back(std::move(e));
  }
  if (!ok) return nullptr;
  bool numbers = true;
  for (const ExprPtr& e : elements) numbers &= e->type.is_scalar() && e->type.is_numeric();
  if (!numbers) return nested_literal(std::move(elements), v, span);
  for (ExprPtr& e : elements) e = to_float(std::move(e));
  Type t = Type::vector(static_cast<uint32_t>(elements.size()));
  return make_node(Op::MakeVector, t, span, std::move(elements));
}

}  // namespace rv::check_detail

