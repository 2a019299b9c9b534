// The mask and array built-ins (any, all, count, where, argmin, argmax,
// with_element, reshape, flatten) and reductions along an axis of a matrix,
// written out by the checker in the operations the engines already have, so
// that the interpreter and both JIT entries compute them alike by
// construction. Masks hold 0.0 and 1.0, so their sums, products and extrema
// are exact.
#include <fmt/format.h>

#include "compiler/check/checker.h"

namespace rv::check_detail {

namespace {

ExprPtr int_const(int64_t v, SourceSpan span) {
  ExprPtr e = make_node(Op::Const, Type::int_(), span);
  e->ivalue = v;
  e->fvalue = static_cast<double>(v);
  return e;
}

}  // namespace

// `axis=k` of a reduction of a matrix: 0 (down the columns) or 1 (along the rows).
std::optional<uint32_t> Checker::axis_of(const Builtin& b, const checked::Expr& arg, const syntax::Call& c) {
  const syntax::Keyword& k = c.keywords[0];
  std::optional<int64_t> v = constant_index(*k.value, "`axis=`");
  if (!v) return std::nullopt;
  if (!arg.type.is_matrix()) {
    diags_.error("RV0112", k.span, fmt::format("`axis=` of a {}: it has one axis", to_string(arg.type)))
        .help(fmt::format("a program sees one environment, so `{}` of a vector runs over the whole vector: "
                          "leave `axis=` out", b.name));
    return std::nullopt;
  }
  if (*v < -2 || *v > 1) {
    diags_.error("RV2007", k.value->span, fmt::format("axis {} is out of bounds for a {}", *v, to_string(arg.type)))
        .note("a matrix has axis 0 (down each column) and axis 1 (along each row), or -2 and -1");
    return std::nullopt;
  }
  return static_cast<uint32_t>(*v < 0 ? *v + 2 : *v);
}

// The reduction `b` of each column (axis 0) or each row (axis 1) of m.
ExprPtr Checker::reduce_axis(const Builtin& b, ExprPtr m, uint32_t axis, SourceSpan span) {
  ExprPtr v = shared_operand(std::move(m));
  const Type t = v->type;
  NodeBuilder g(span);
  uint32_t outer = axis == 1 ? t.rows : t.cols(), inner = axis == 1 ? t.cols() : t.rows;
  std::vector<ExprPtr> results;
  for (uint32_t o = 0; o < outer; ++o) {
    std::vector<uint32_t> picks;
    for (uint32_t i = 0; i < inner; ++i) picks.push_back(axis == 1 ? o * t.cols() + i : i * t.cols() + o);
    ExprPtr part = gather(clone_leaf(*v), picks, Type::vector(inner), span);
    results.push_back(g.call(b.id, Type::float_(), NodeBuilder::one(std::move(part))));
  }
  return g.vec(std::move(results));
}

ExprPtr Checker::mask_call(const Builtin& b, std::vector<ExprPtr> args, const syntax::Call& c, SourceSpan span) {
  if (b.id == BuiltinId::Where) return where(std::move(args), c, span);
  if (!args[0]->type.is_mask()) {
    diags_.error("RV2003", c.args[0]->span,
                 fmt::format("`{}` takes a mask; this is a {}", b.name, to_string(args[0]->type)))
        .help(args[0]->type.is_bool() ? (b.id == BuiltinId::Count ? "for one bool, `int(b)` is 1 or 0"
                                                                  : "a bool is its own answer: write it as it is")
                                      : "a comparison of a vector gives a mask, as `" + std::string(b.name) +
                                            "(v > 0.0)`");
    return nullptr;
  }
  NodeBuilder g(span);
  Type t = args[0]->type;
  args[0]->type = Type::vector(t.length);
  switch (b.id) {
    case BuiltinId::Any:
      return make_node(Op::Gt, Type::bool_(), span,
                       NodeBuilder::two(g.call(BuiltinId::MaxOf, Type::float_(), std::move(args)), g.num(0.5)));
    case BuiltinId::All:
      return make_node(Op::Gt, Type::bool_(), span,
                       NodeBuilder::two(g.call(BuiltinId::MinOf, Type::float_(), std::move(args)), g.num(0.5)));
    default:  // Count
      return g.call(BuiltinId::ToInt, Type::int_(),
                    NodeBuilder::one(g.call(BuiltinId::Sum, Type::float_(), std::move(args))));
  }
}

// where(m, a, b): per element; m may be a bool (then it chooses a whole value).
ExprPtr Checker::where(std::vector<ExprPtr> args, const syntax::Call& c, SourceSpan span) {
  const Type mt = args[0]->type;
  if (!mt.is_mask() && !mt.is_bool()) {
    diags_.error("RV2003", c.args[0]->span, "`where` chooses by a mask or a bool; this is a " + to_string(mt))
        .help("compare to make one, as `where(d < 0.1, 1.0, 0.0)`");
    return nullptr;
  }
  for (std::size_t i = 1; i < 3; ++i) {
    if (!args[i]->type.is_numeric()) {
      diags_.error("RV2003", c.args[i]->span,
                   fmt::format("`where` chooses between numbers; argument {} is a {}", i + 1, to_string(args[i]->type)))
          .help("write `float(...)` to use truth values as 1.0 and 0.0");
      return nullptr;
    }
  }
  std::optional<Type> shape = Type::float_();
  if (args[1]->type.is_vector() || args[2]->type.is_vector()) shape = broadcast_shape(args[1]->type, args[2]->type);
  if (shape && mt.is_mask()) shape = broadcast_shape(mt, *shape);
  if (!shape) {
    diags_.error("RV2006", span, "the arguments of `where` have shapes that do not combine")
        .note(fmt::format("they are {}, {} and {}; {}", to_string(mt), to_string(args[1]->type),
                          to_string(args[2]->type), kShapeNote));
    return nullptr;
  }
  if (mt.is_bool()) {
    std::vector<ExprPtr> sel;
    sel.push_back(std::move(args[0]));
    sel.push_back(shape->is_vector() ? broadcast_to(std::move(args[1]), *shape) : to_float(std::move(args[1])));
    sel.push_back(shape->is_vector() ? broadcast_to(std::move(args[2]), *shape) : to_float(std::move(args[2])));
    return make_node(Op::Select, *shape, span, std::move(sel));
  }
  args[0]->type = mt.as_mask(false);
  return each_element(*shape, std::move(args), span, [&](std::vector<ExprPtr> at) {
    at[0] = truth_of(std::move(at[0]));
    return make_node(Op::Select, Type::float_(), span, std::move(at));
  });
}

ExprPtr Checker::array_call(const Builtin& b, std::vector<ExprPtr> args, const syntax::Call& c, SourceSpan span) {
  const Type t = args[0]->type;
  bool reshape = b.id == BuiltinId::Reshape || b.id == BuiltinId::Flatten;
  bool fits = reshape ? t.is_vector() && (b.id == BuiltinId::Reshape || t.is_matrix())
                      : t.is_vector() && !t.is_matrix() && !t.is_mask();
  if (!fits) {
    Diagnostic& d = diags_.error("RV2003", c.args[0]->span,
                                 fmt::format("`{}` takes a {}; this is a {}", b.name,
                                             b.id == BuiltinId::Flatten ? "float[N, M]" : "float[N]", to_string(t)));
    if (t.is_matrix() && (b.id == BuiltinId::Argmin || b.id == BuiltinId::Argmax)) {
      d.help(fmt::format("reduce each row first, as `{}(norm(p - t, axis=1))`", b.name));
    } else {
      d.note(fmt::format("`{}`: {}", b.signature, b.doc));
    }
    return nullptr;
  }
  switch (b.id) {
    case BuiltinId::Argmin: return arg_extreme(std::move(args[0]), true, span);
    case BuiltinId::Argmax: return arg_extreme(std::move(args[0]), false, span);
    case BuiltinId::WithElement: return with_element(std::move(args), c, span);
    case BuiltinId::Flatten: args[0]->type = Type::vector(t.length).as_mask(t.mask); return std::move(args[0]);
    default: return reshaped(std::move(args), c);
  }
}

// The first index of the smallest (largest) element, or of the first NaN:
// a left fold keeping the best value and its index, each step computed once.
ExprPtr Checker::arg_extreme(ExprPtr v, bool smallest, SourceSpan span) {
  ExprPtr vec = shared_operand(std::move(v));
  NodeBuilder g(span);
  ExprPtr best = shared_operand(g.at(*vec, 0));
  ExprPtr index = int_const(0, span);
  for (uint32_t k = 1; k < vec->type.length; ++k) {
    ExprPtr x = shared_operand(g.at(*vec, k));
    ExprPtr better = make_node(smallest ? Op::Lt : Op::Gt, Type::bool_(), span,
                               NodeBuilder::two(clone_leaf(*x), clone_leaf(*best)));
    ExprPtr x_nan = make_node(Op::Ne, Type::bool_(), span, NodeBuilder::two(clone_leaf(*x), clone_leaf(*x)));
    ExprPtr best_ok = make_node(Op::Eq, Type::bool_(), span, NodeBuilder::two(clone_leaf(*best), clone_leaf(*best)));
    ExprPtr nan_first = make_node(Op::And, Type::bool_(), span, NodeBuilder::two(std::move(x_nan), std::move(best_ok)));
    ExprPtr take = shared_operand(
        make_node(Op::Or, Type::bool_(), span, NodeBuilder::two(std::move(better), std::move(nan_first))));
    std::vector<ExprPtr> pick_index, pick_value;
    pick_index.push_back(clone_leaf(*take));
    pick_index.push_back(int_const(k, span));
    pick_index.push_back(std::move(index));
    index = shared_operand(make_node(Op::Select, Type::int_(), span, std::move(pick_index)));
    if (k + 1 == vec->type.length) break;
    pick_value.push_back(clone_leaf(*take));
    pick_value.push_back(clone_leaf(*x));
    pick_value.push_back(std::move(best));
    best = shared_operand(make_node(Op::Select, Type::float_(), span, std::move(pick_value)));
  }
  return index;
}

ExprPtr Checker::with_element(std::vector<ExprPtr> args, const syntax::Call& c, SourceSpan span) {
  const Type t = args[0]->type;
  std::optional<int64_t> i = constant_value(*args[1], c.args[1]->span, "the index of `with_element`");
  std::optional<uint32_t> k = i ? in_bounds(*i, t, t.length, "index", c.args[1]->span) : std::nullopt;
  if (!k) return nullptr;
  if (!(args[2]->type.is_scalar() && args[2]->type.is_numeric())) {
    diags_.error("RV2003", c.args[2]->span, "the new element of `with_element` is a number; this is a " +
                                                to_string(args[2]->type));
    return nullptr;
  }
  ExprPtr v = shared_operand(std::move(args[0]));
  NodeBuilder g(span);
  std::vector<ExprPtr> elements;
  for (uint32_t j = 0; j < t.length; ++j) {
    elements.push_back(j == *k ? to_float(std::move(args[2])) : g.at(*v, j));
  }
  return g.vec(std::move(elements));
}

ExprPtr Checker::reshaped(std::vector<ExprPtr> args, const syntax::Call& c) {
  const Type t = args[0]->type;
  std::optional<int64_t> dims[2];
  for (int i = 0; i < 2; ++i) {
    dims[i] = constant_value(*args[i + 1], c.args[i + 1]->span, "the shape of `reshape`");
    if (!dims[i]) return nullptr;
  }
  if (*dims[0] < 1 || *dims[1] < 1 || *dims[0] * *dims[1] != t.length) {
    diags_.error("RV2006", c.callee_span,
                 fmt::format("`reshape` of a {} ({} elements) to {} x {}", to_string(t), t.length, *dims[0], *dims[1]))
        .note("the new shape has as many elements as the old one, and both sides are at least 1");
    return nullptr;
  }
  args[0]->type = Type::matrix(static_cast<uint32_t>(*dims[0]), static_cast<uint32_t>(*dims[1])).as_mask(t.mask);
  return std::move(args[0]);
}

}  // namespace rv::check_detail
