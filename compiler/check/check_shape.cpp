// Shapes of the checker: matrices float[N, M] and masks bool[N] / bool[N, M].
// The engines know only scalars and flat float vectors, so every operation on
// a matrix or a mask is written out here in flat-vector operations: a matrix
// is its elements row after row, a mask a vector of 0.0 and 1.0. A float[M]
// combines with each row of a float[N, M] (numpy's broadcasting of a trailing
// axis); other shapes combine only with their equal or with a scalar.
#include <fmt/format.h>

#include "compiler/check/checker.h"
#include "compiler/syntax/printer.h"

namespace rv::check_detail {

std::optional<Type> broadcast_shape(Type a, Type b) {
  a = a.as_mask(false);
  b = b.as_mask(false);
  if (a.is_scalar()) return b.is_scalar() ? std::nullopt : std::optional<Type>(b);
  if (b.is_scalar() || a == b) return a;
  if (a.is_matrix() && !b.is_matrix() && b.length == a.cols()) return a;
  if (b.is_matrix() && !a.is_matrix() && a.length == b.cols()) return b;
  return std::nullopt;
}

std::string shape_mismatch(const char* what, Type a, Type b) {
  if (!a.is_matrix() && !b.is_matrix()) {
    return fmt::format("{} of vectors of different lengths: {} and {}", what, to_string(a), to_string(b));
  }
  return fmt::format("{} of a {} and a {}: the shapes do not combine", what, to_string(a), to_string(b));
}

const char* kShapeNote =
    "shapes combine when they are equal, when one is a scalar, or a float[M] with each row of a float[N, M]";

// A float scalar, or `e` at `target`'s shape: a scalar is broadcast, a row
// float[M] repeated for each of the N rows of a float[N, M].
ExprPtr Checker::broadcast_to(ExprPtr e, Type target) {
  target = target.as_mask(false);
  if (e->type.is_scalar()) return coerce(std::move(e), target);
  if (e->type.length == target.length) {  // the same elements (a mask read as numbers, a retyped shape)
    e->type = target;
    return e;
  }
  ExprPtr row = shared_operand(std::move(e));
  NodeBuilder g(row->span);
  std::vector<ExprPtr> elements;
  for (uint32_t k = 0; k < target.length; ++k) elements.push_back(g.at(*row, k % row->type.length));
  ExprPtr out = g.vec(std::move(elements));
  out->type = target;
  return out;
}

// Element k of a shared operand (a leaf) read at the shape `target`.
ExprPtr element_of(const checked::Expr& leaf, Type target, uint32_t k, SourceSpan span) {
  if (leaf.type.is_scalar()) return to_float(clone_leaf(leaf));
  NodeBuilder g(span);
  return g.at(leaf, leaf.type.length == target.length ? k : k % leaf.type.length);
}

// The vector of f(elements k of each operand) for every k of `shape`, each
// operand computed once.
ExprPtr Checker::each_element(Type shape, std::vector<ExprPtr> operands, SourceSpan span,
                              const std::function<ExprPtr(std::vector<ExprPtr>)>& f) {
  for (ExprPtr& o : operands) o = shared_operand(std::move(o));
  std::vector<ExprPtr> elements;
  for (uint32_t k = 0; k < shape.length; ++k) {
    std::vector<ExprPtr> at;
    for (const ExprPtr& o : operands) at.push_back(element_of(*o, shape, k, span));
    elements.push_back(f(std::move(at)));
  }
  return make_node(Op::MakeVector, shape, span, std::move(elements));
}

// A truth value as a mask element (1.0 or 0.0), and back.
ExprPtr mask_element(ExprPtr b) {
  SourceSpan span = b->span;
  NodeBuilder g(span);
  return g.call(BuiltinId::ToFloat, Type::float_(), NodeBuilder::one(std::move(b)));
}

ExprPtr truth_of(ExprPtr element) {
  SourceSpan span = element->span;
  NodeBuilder g(span);
  return make_node(Op::Ne, Type::bool_(), span, NodeBuilder::two(std::move(element), g.num(0.0)));
}

// `a < b` with a vector or matrix side: a mask, element by element.
ExprPtr Checker::compare_elements(Op op, ExprPtr lhs, ExprPtr rhs, SourceSpan lspan, SourceSpan rspan,
                                  const char* sym) {
  Type lt = lhs->type, rt = rhs->type;
  SourceSpan span = SourceSpan::cover(lspan, rspan);
  bool masks = lt.is_mask() || rt.is_mask() || lt.is_bool() || rt.is_bool();
  bool equality = op == Op::Eq || op == Op::Ne;
  if (masks && !((lt.is_mask() || lt.is_bool()) && (rt.is_mask() || rt.is_bool()) && equality)) {
    SourceSpan where = lt.is_mask() || lt.is_bool() ? lspan : rspan;
    diags_.error("RV2001", where, fmt::format("`{}` of a {} and a {}", sym, to_string(lt), to_string(rt)))
        .help("masks compare only with `==` and `!=` to other masks or bools");
    return nullptr;
  }
  std::optional<Type> shape = broadcast_shape(lt, rt);
  if (!shape) {
    diags_.error("RV2006", span, shape_mismatch(fmt::format("`{}`", sym).c_str(), lt, rt)).note(kShapeNote);
    return nullptr;
  }
  if (lt.is_bool()) lhs = mask_element(std::move(lhs));
  if (rt.is_bool()) rhs = mask_element(std::move(rhs));
  return each_element(shape->as_mask(), NodeBuilder::two(std::move(lhs), std::move(rhs)), span,
                      [&](std::vector<ExprPtr> at) {
                        return mask_element(make_node(op, Type::bool_(), span, std::move(at)));
                      });
}

// `and`, `or` of masks (a bool scalar applies to every element): 0/1
// products and maxima, exact.
ExprPtr Checker::logical_elements(bool is_and, ExprPtr lhs, ExprPtr rhs, SourceSpan span) {
  std::optional<Type> shape = broadcast_shape(lhs->type, rhs->type);
  if (!shape) {
    diags_.error("RV2006", span, shape_mismatch(is_and ? "`and`" : "`or`", lhs->type, rhs->type)).note(kShapeNote);
    return nullptr;
  }
  if (lhs->type.is_bool()) lhs = mask_element(std::move(lhs));
  if (rhs->type.is_bool()) rhs = mask_element(std::move(rhs));
  lhs = broadcast_to(std::move(lhs), *shape);
  rhs = broadcast_to(std::move(rhs), *shape);
  NodeBuilder g(span);
  ExprPtr out = is_and ? g.bin(Op::Mul, std::move(lhs), std::move(rhs))
                       : g.call(BuiltinId::Max, *shape, NodeBuilder::two(std::move(lhs), std::move(rhs)));
  out->type = shape->as_mask();
  return out;
}

ExprPtr Checker::not_elements(ExprPtr m, SourceSpan span) {
  NodeBuilder g(span);
  Type t = m->type;
  ExprPtr out = g.bin(Op::Sub, g.broadcast(g.num(1.0), t.length), std::move(m));
  out->type = t;
  return out;
}

// ------------------------------------------------------------------ subscripts

// The indices a range `lo:hi:step` selects of n (rows, columns or elements).
std::optional<std::vector<uint32_t>> Checker::range_indices(const syntax::Expr* lo_e, const syntax::Expr* hi_e,
                                                            const syntax::Expr* step_e, Type base,
                                                            int64_t n, SourceSpan span) {
  std::optional<int64_t> lo = lo_e ? constant_index(*lo_e, "a slice bound") : 0;
  std::optional<int64_t> hi = hi_e ? constant_index(*hi_e, "a slice bound") : std::optional<int64_t>(n);
  if (!lo || !hi) return std::nullopt;
  int64_t a = *lo < 0 ? *lo + n : *lo;
  int64_t b = *hi < 0 ? *hi + n : *hi;
  for (auto [value, bound, src] : {std::tuple{a, *lo, lo_e}, std::tuple{b, *hi, hi_e}}) {
    if (src && (value < 0 || value > n)) {
      diags_.error("RV2007", src->span,
                   fmt::format("slice bound {} is out of bounds for {}a {}", bound,
                               base.is_matrix() ? "an axis of " : "", to_string(base)))
          .note(fmt::format("slice bounds lie in 0..{} (or -{}..-1)", n, n));
      return std::nullopt;
    }
  }
  int64_t step = 1;
  if (step_e) {
    std::optional<int64_t> k = constant_index(*step_e, "a slice step");
    if (!k) return std::nullopt;
    if (*k <= 0) {
      diags_.error("RV2007", step_e->span, fmt::format("a slice step must be positive; this is {}", *k))
          .note("there are no reversed slices; write the elements out, as `[v[2], v[1], v[0]]`");
      return std::nullopt;
    }
    step = *k;
  }
  if (a >= b) {
    diags_.error("RV2012", span, fmt::format("the slice [{}:{}] selects no elements", a, b));
    return std::nullopt;
  }
  std::vector<uint32_t> out;
  for (int64_t k = a; k < b; k += step) out.push_back(static_cast<uint32_t>(k));
  return out;
}

std::optional<uint32_t> Checker::index_in(const syntax::Expr& index, Type base, int64_t n, const char* what) {
  std::optional<int64_t> i = constant_index(index, "an index");
  if (!i) return std::nullopt;
  return in_bounds(*i, base, n, what, index.span);
}

std::optional<uint32_t> Checker::in_bounds(int64_t i, Type base, int64_t n, const char* what, SourceSpan span) {
  int64_t k = i < 0 ? i + n : i;
  if (k < 0 || k >= n) {
    diags_.error("RV2007", span, fmt::format("{} {} is out of bounds for a {}", what, i, to_string(base)))
        .note(fmt::format("valid indices are 0 to {}, or -{} to -1", n - 1, n));
    return std::nullopt;
  }
  return static_cast<uint32_t>(k);
}

// Elements `picks` of a (shared) base as a value of type `type`: a Slice when
// they are contiguous, element reads otherwise.
ExprPtr Checker::gather(ExprPtr base, const std::vector<uint32_t>& picks, Type type, SourceSpan span) {
  bool contiguous = true;
  for (std::size_t i = 1; i < picks.size(); ++i) contiguous &= picks[i] == picks[i - 1] + 1;
  if (contiguous && picks.size() > 1) {
    ExprPtr e = make_node(Op::Slice, type, span, NodeBuilder::one(std::move(base)));
    e->start = picks[0];
    return e;
  }
  ExprPtr v = shared_operand(std::move(base));
  NodeBuilder g(span);
  std::vector<ExprPtr> elements;
  for (uint32_t k : picks) elements.push_back(g.at(*v, k));
  if (type.is_scalar()) return std::move(elements[0]);
  ExprPtr out = g.vec(std::move(elements));
  out->type = type;
  return out;
}

// A single element of a mask is a bool; of anything else a float.
ExprPtr Checker::element_value(ExprPtr base, uint32_t k, SourceSpan span) {
  bool mask = base->type.is_mask();
  ExprPtr e = make_node(Op::Index, Type::float_(), span, NodeBuilder::one(std::move(base)));
  e->start = k;
  return mask ? truth_of(std::move(e)) : std::move(e);
}

// `v[i]`: an element, or row i of a matrix.
ExprPtr Checker::index_value(ExprPtr base, const syntax::Expr& index, SourceSpan span) {
  const Type t = base->type;
  int64_t n = t.is_matrix() ? t.rows : t.length;
  std::optional<uint32_t> k = index_in(index, t, n, t.is_matrix() ? "row" : "index");
  if (!k) return nullptr;
  if (!t.is_matrix()) return element_value(std::move(base), *k, span);
  std::vector<uint32_t> picks;
  for (uint32_t j = 0; j < t.cols(); ++j) picks.push_back(*k * t.cols() + j);
  return gather(std::move(base), picks, Type::vector(t.cols()).as_mask(t.mask), span);
}

// `v[lo:hi:step]`: elements, or rows of a matrix.
ExprPtr Checker::slice_value(ExprPtr base, const syntax::Expr* lo, const syntax::Expr* hi, const syntax::Expr* step,
                             SourceSpan span) {
  const Type t = base->type;
  auto picks = range_indices(lo, hi, step, t, t.is_matrix() ? t.rows : t.length, span);
  if (!picks) return nullptr;
  auto count = static_cast<uint32_t>(picks->size());
  if (!t.is_matrix()) return gather(std::move(base), *picks, Type::vector(count).as_mask(t.mask), span);
  std::vector<uint32_t> elements;
  for (uint32_t r : *picks) {
    for (uint32_t j = 0; j < t.cols(); ++j) elements.push_back(r * t.cols() + j);
  }
  return gather(std::move(base), elements, Type::matrix(count, t.cols()).as_mask(t.mask), span);
}

// One subscript of `m[r, c]` as the indices it selects; `single` when it is
// an index (the axis is dropped) rather than a range.
std::optional<std::vector<uint32_t>> Checker::axis_picks(const syntax::Expr& sub, Type base, int64_t n,
                                                        const char* what, bool& single) {
  if (const auto* r = sub.as<syntax::Range>()) {
    single = false;
    return range_indices(r->lo.get(), r->hi.get(), r->step.get(), base, n, sub.span);
  }
  single = true;
  std::optional<uint32_t> k = index_in(sub, base, n, what);
  if (!k) return std::nullopt;
  return std::vector<uint32_t>{*k};
}

ExprPtr Checker::matrix_subscript(const syntax::MatrixSubscript& m, SourceSpan span) {
  ExprPtr base = expr(*m.base);
  if (!base) return nullptr;
  const Type t = base->type;
  if (!t.is_matrix()) return vector_with_two_subscripts(std::move(base), m, span);
  bool row_single = false, col_single = false;
  auto rows = axis_picks(*m.row, t, t.rows, "row", row_single);
  auto cols = axis_picks(*m.col, t, t.cols(), "column", col_single);
  if (!rows || !cols) return nullptr;
  if (row_single && col_single) return element_value(std::move(base), (*rows)[0] * t.cols() + (*cols)[0], span);
  std::vector<uint32_t> picks;
  for (uint32_t r : *rows) {
    for (uint32_t c : *cols) picks.push_back(r * t.cols() + c);
  }
  auto nr = static_cast<uint32_t>(rows->size()), nc = static_cast<uint32_t>(cols->size());
  Type type = row_single ? Type::vector(nc) : col_single ? Type::vector(nr) : Type::matrix(nr, nc);
  return gather(std::move(base), picks, type.as_mask(t.mask), span);
}

// `x[:, a:b]` on a vector: the batch dimension of Python training code.
ExprPtr Checker::vector_with_two_subscripts(ExprPtr base, const syntax::MatrixSubscript& m, SourceSpan span) {
  if (!base->type.is_vector()) {
    diags_.error("RV2009", m.base->span, "only vectors and matrices can be indexed; this is a " + to_string(base->type));
    return nullptr;
  }
  const auto* r = m.row->as<syntax::Range>();
  std::string base_text = print_expr(*m.base), rest = print_expr(*m.col);
  if (r && !r->lo && !r->hi && !r->step) {
    diags_.error("RV0111", m.row->span, "a program sees one environment: there is no batch dimension")
        .suggest(base_text + "[" + rest + "]", "write `" + base_text + "[" + rest + "]`")
        .note("the reward is evaluated for each environment on its own; batching is revolvec's job");
  } else {
    diags_.error("RV0111", m.col->span, "a " + to_string(base->type) + " takes one index or slice")
        .help("only matrices float[N, M] take two: write `" + base_text + "[" + print_expr(*m.row) + "]`");
    return nullptr;
  }
  if (const auto* c = m.col->as<syntax::Range>()) {
    return slice_value(std::move(base), c->lo.get(), c->hi.get(), c->step.get(), span);
  }
  return index_value(std::move(base), *m.col, span);
}

// `[[1, 2], [3, 4]]`: rows of equal length make a matrix; `[a > 0, b > 0]`
// (bools) a mask.
ExprPtr Checker::nested_literal(std::vector<ExprPtr> elements, const syntax::VectorLit& v, SourceSpan span) {
  const Type first = elements[0]->type;
  bool numbers = first.is_scalar() && first.is_numeric();
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const Type t = elements[i]->type;
    bool fits = numbers ? t.is_scalar() && t.is_numeric()
                        : first.is_bool() ? t.is_bool() : (t == first && t.is_vector() && !t.is_matrix());
    if (fits) continue;
    if (numbers) {
      Diagnostic& d = diags_.error("RV2013", v.elements[i]->span, "vector elements must be numbers; this is a " + to_string(t));
      if (t.is_bool()) d.help("`float(...)` makes a bool a number; a literal of bools only is a mask");
    } else {
      diags_.error("RV2013", v.elements[i]->span,
                   fmt::format("the elements of this literal are {}s, as element 1 is; element {} is a {}",
                               to_string(first), i + 1, to_string(t)))
          .note("a literal holds numbers (a float[N]), bools (a mask bool[N]) or rows of one length (a matrix)");
    }
    return nullptr;
  }
  auto n = static_cast<uint32_t>(elements.size());
  if (first.is_bool()) {
    for (ExprPtr& e : elements) e = mask_element(std::move(e));
    return make_node(Op::MakeVector, Type::vector(n).as_mask(), span, std::move(elements));
  }
  if (uint64_t{n} * first.length > kMaxVectorLength) {
    diags_.error("RV2013", span, fmt::format("a matrix literal has at most {} elements", kMaxVectorLength));
    return nullptr;
  }
  std::vector<ExprPtr> flat;
  for (ExprPtr& row : elements) {
    ExprPtr r = shared_operand(std::move(row));
    NodeBuilder g(span);
    for (uint32_t j = 0; j < first.length; ++j) flat.push_back(g.at(*r, j));
  }
  return make_node(Op::MakeVector, Type::matrix(n, first.length).as_mask(first.mask), span, std::move(flat));
}

}  // namespace rv::check_detail
