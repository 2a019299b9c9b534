#include "compiler/generate/random_program.h"

#include <algorithm>

#include "compiler/support/random.h"
#include "compiler/support/text.h"

namespace rv {

namespace {

using namespace syntax;

struct Var {
  std::string name;
  Type type;
};

ExprPtr node(decltype(Expr::node) n) {
  auto e = std::make_unique<Expr>();
  e->node = std::move(n);
  return e;
}

ExprPtr float_lit(double v) {
  std::string text = format_double(v);
  return node(NumberLit{text, false, v, 0});
}

ExprPtr int_lit(int64_t v) {
  ExprPtr lit = node(NumberLit{std::to_string(v < 0 ? -v : v), true, 0, v < 0 ? -v : v});
  return v < 0 ? node(Unary{UnaryOp::Neg, std::move(lit)}) : std::move(lit);
}

ExprPtr name(const std::string& n) { return node(Name{n}); }

ExprPtr call(std::string callee, std::vector<ExprPtr> args) {
  return node(Call{std::move(callee), {}, std::move(args), {}});
}

std::vector<ExprPtr> list(ExprPtr a) {
  std::vector<ExprPtr> v;
  v.push_back(std::move(a));
  return v;
}

std::vector<ExprPtr> list(ExprPtr a, ExprPtr b) {
  std::vector<ExprPtr> v = list(std::move(a));
  v.push_back(std::move(b));
  return v;
}

std::vector<ExprPtr> list(ExprPtr a, ExprPtr b, ExprPtr c) {
  std::vector<ExprPtr> v = list(std::move(a), std::move(b));
  v.push_back(std::move(c));
  return v;
}

const char* const kUnaryMath[] = {"exp", "expm1", "log", "log1p", "log2", "log10", "sqrt", "abs",
                                  "sign", "tanh", "sigmoid", "softplus", "relu", "sin", "cos",
                                  "tan", "asin", "acos", "atan", "sinh", "cosh", "floor", "ceil",
                                  "round"};
const char* const kBinaryMath[] = {"pow", "atan2", "hypot", "min", "max"};
const char* const kReductions[] = {"sum", "mean", "prod", "std", "var", "norm", "min", "max"};
const double kFloats[] = {0.0, 0.5, 1.0, 2.0, 3.25, 10.0, 0.1, 1e-300, 1e300,
                          1.7976931348623157e308, 2.5e-3, 123.456, 709.0, 1e-5};
const int64_t kInts[] = {0, 1, 2, 3, 7, 100, 1000000, 9223372036854775807};

class Generator {
 public:
  Generator(const Schema& schema, uint64_t seed, const GeneratorOptions& o)
      : schema_(schema), rng_(seed), opt_(o) {}

  Program run() {
    Program p;
    p.name = "generated";
    p.env = schema_.name;
    choose_inputs(p);
    for (int k = 0, n = pick(0, opt_.max_lets); k < n; ++k) p.body.statements.push_back(let_stmt());
    if (chance(opt_.if_statement_probability)) p.body.statements.push_back(if_stmt());
    for (int k = 0, n = pick(1, opt_.max_components); k < n; ++k) {
      std::string c = fresh("c");
      p.body.statements.push_back(stmt(ComponentStmt{c, {}, gen_float(opt_.max_depth)}));
      scope_.push_back({c, Type::float_()});
    }
    if (chance(opt_.explicit_total_probability)) {
      p.body.statements.push_back(stmt(TotalStmt{gen_float(opt_.max_depth)}));
    }
    if (opt_.arrays && chance(0.25)) p.body.statements.push_back(stmt(SuccessStmt{gen_bool(opt_.max_depth), {}}));
    return p;
  }

 private:
  const Schema& schema_;
  Rng rng_;
  GeneratorOptions opt_;
  std::vector<Var> scope_;
  int counter_ = 0;

  int pick(int lo, int hi) { return static_cast<int>(rng_.between(lo, hi)); }
  bool chance(double p) { return rng_.chance(p); }
  template <class T, std::size_t N>
  const T& one_of(const T (&items)[N]) { return items[static_cast<std::size_t>(pick(0, N - 1))]; }
  // A function name from `allowed`, or from `all` when `allowed` is empty
  // (then drawing exactly as one_of does, so default seeds keep their programs).
  template <std::size_t N>
  std::string function(const std::vector<std::string>& allowed, const char* const (&all)[N]) {
    if (allowed.empty()) return one_of(all);
    return allowed[static_cast<std::size_t>(pick(0, static_cast<int>(allowed.size()) - 1))];
  }
  std::string fresh(const char* stem) { return stem + std::to_string(counter_++); }

  static Stmt stmt(decltype(Stmt::node) n) {
    Stmt s;
    s.node = std::move(n);
    return s;
  }

  void choose_inputs(Program& p) {
    std::vector<const SchemaVariable*> all;
    for (const SchemaVariable& v : schema_.variables) all.push_back(&v);
    for (const SchemaVariable& v : schema_.slices) all.push_back(&v);
    rng_.shuffle(all);
    int n = pick(1, std::min<int>(opt_.max_inputs, static_cast<int>(all.size())));
    for (int k = 0; k < n; ++k) {
      const SchemaVariable& v = *all[static_cast<std::size_t>(k)];
      Param param;
      param.name = v.name;
      param.type = syntax::type_name(v.type);
      p.params.push_back(std::move(param));
      scope_.push_back({v.name, v.type});
    }
  }

  Type random_type() {
    int r = pick(0, 99);
    if (r < 50) return Type::float_();
    if (r < 65) return Type::int_();
    if (r < 80) return Type::bool_();
    return Type::vector(vector_length());
  }

  uint32_t vector_length() {
    std::vector<uint32_t> lengths;
    for (const Var& v : scope_) {
      if (v.type.is_vector()) lengths.push_back(v.type.length);
    }
    if (!lengths.empty() && chance(0.7)) {
      uint32_t n = lengths[static_cast<std::size_t>(pick(0, static_cast<int>(lengths.size()) - 1))];
      return chance(0.5) ? n : static_cast<uint32_t>(pick(1, static_cast<int>(n)));
    }
    return static_cast<uint32_t>(pick(1, opt_.max_literal_vector));
  }

  Stmt let_stmt() {
    Type t = random_type();
    std::string n = fresh("l");
    Stmt s = stmt(LetStmt{n, {}, gen(t, opt_.max_depth)});
    scope_.push_back({n, t});
    return s;
  }

  // if/elif/else defining the same new names on every branch.
  Stmt if_stmt() {
    IfStmt s;
    int conditions = pick(1, 2);
    std::vector<Var> defined;
    for (int k = 0, n = pick(1, 2); k < n; ++k) defined.push_back({fresh("b"), random_type()});
    for (int k = 0; k < conditions; ++k) s.conditions.push_back(gen_bool(2));
    for (int k = 0; k <= conditions; ++k) {
      Block block;
      std::size_t outer = scope_.size();
      if (chance(0.5)) block.statements.push_back(let_stmt());  // branch-local
      for (const Var& d : defined) block.statements.push_back(stmt(LetStmt{d.name, {}, gen(d.type, 3)}));
      scope_.resize(outer);
      if (k < conditions) s.blocks.push_back(std::move(block));
      else s.else_block = std::move(block);
    }
    for (const Var& d : defined) scope_.push_back(d);
    return stmt(std::move(s));
  }

  std::vector<const Var*> vars_of(Type t) {
    std::vector<const Var*> out;
    for (const Var& v : scope_) {
      if (v.type == t) out.push_back(&v);
    }
    return out;
  }

  const Var* any_var(Type t) {
    std::vector<const Var*> vs = vars_of(t);
    return vs.empty() ? nullptr : vs[static_cast<std::size_t>(pick(0, static_cast<int>(vs.size()) - 1))];
  }

  ExprPtr gen(Type t, int depth) {
    if (t.is_vector()) return gen_vector(t.length, depth);
    if (t.kind == ScalarKind::Int) return gen_int(depth);
    if (t.kind == ScalarKind::Bool) return gen_bool(depth);
    return gen_float(depth);
  }

  ExprPtr conditional(Type t, int depth) {
    Conditional c;
    for (int k = 0, n = pick(1, 2); k < n; ++k) {
      c.conditions.push_back(gen_bool(depth - 1));
      c.values.push_back(gen(t, depth - 1));
    }
    c.otherwise = gen(t, depth - 1);
    return node(std::move(c));
  }

  ExprPtr float_leaf() {
    int r = pick(0, 9);
    if (r < 4) {
      if (const Var* v = any_var(Type::float_())) return name(v->name);
    }
    if (r < 6) {
      for (const Var& v : scope_) {
        if (v.type.is_vector() && chance(0.5)) {
          int64_t n = v.type.length;
          int64_t k = pick(0, static_cast<int>(n) - 1);
          return node(Index{name(v.name), int_lit(chance(0.3) ? k - n : k)});
        }
      }
    }
    if (r < 7) return int_leaf();
    if (chance(0.5)) return float_lit(one_of(kFloats));
    return float_lit(std::round(rng_.uniform(-20, 20) * 1000) / 1000);
  }

  ExprPtr gen_float(int depth) {
    if (depth <= 0 || chance(0.25)) return float_leaf();
    switch (pick(0, 10)) {
      case 0: case 1: {
        static const BinaryOp ops[] = {BinaryOp::Add, BinaryOp::Sub, BinaryOp::Mul, BinaryOp::Div,
                                       BinaryOp::FloorDiv, BinaryOp::Mod, BinaryOp::Pow};
        BinaryOp op = one_of(ops);
        ExprPtr rhs = op == BinaryOp::Pow && chance(0.4) ? int_lit(2) : gen_float(depth - 1);
        return node(Binary{op, gen_float(depth - 1), std::move(rhs)});
      }
      case 2: return node(Unary{UnaryOp::Neg, gen_float(depth - 1)});
      case 3: return call(function(opt_.unary_math, kUnaryMath), list(gen_float(depth - 1)));
      case 4: return call(function(opt_.binary_math, kBinaryMath), list(gen_float(depth - 1), gen_float(depth - 1)));
      case 5: {
        std::vector<ExprPtr> a = list(gen_float(depth - 1), gen_float(depth - 1));
        a.push_back(gen_float(depth - 1));
        return call("clip", std::move(a));
      }
      case 6: {
        uint32_t n = vector_length();
        if (opt_.arrays && chance(0.15)) return matrix_scalar(depth);
        if (chance(0.2)) return call("dot", list(gen_vector(n, depth - 1), gen_vector(n, depth - 1)));
        if (opt_.geometry && chance(0.1)) {
          return call("angle_between", list(gen_vector(n, depth - 1), gen_vector(n, depth - 1)));
        }
        return call(one_of(kReductions), list(gen_vector(n, depth - 1)));
      }
      case 7: return conditional(Type::float_(), depth);
      case 8: return call("float", list(chance(0.5) ? gen_bool(depth - 1) : gen_int(depth - 1)));
      case 9: {
        uint32_t n = vector_length();
        return node(Index{gen_vector(n, depth - 1), int_lit(pick(0, static_cast<int>(n) - 1))});
      }
      default: return gen_int(depth - 1);
    }
  }

  ExprPtr int_leaf() {
    int r = pick(0, 9);
    if (r < 4) {
      if (const Var* v = any_var(Type::int_())) return name(v->name);
    }
    if (r < 5) {
      for (const Var& v : scope_) {
        if (v.type.is_vector()) return call("len", list(name(v.name)));
      }
    }
    return int_lit(chance(0.8) ? pick(0, 12) : one_of(kInts));
  }

  ExprPtr gen_int(int depth) {
    if (depth <= 0 || chance(0.3)) return int_leaf();
    switch (pick(0, 6)) {
      case 0: case 1: {
        static const BinaryOp ops[] = {BinaryOp::Add, BinaryOp::Sub, BinaryOp::Mul,
                                       BinaryOp::FloorDiv, BinaryOp::Mod};
        return node(Binary{one_of(ops), gen_int(depth - 1), gen_int(depth - 1)});
      }
      case 2: return node(Unary{UnaryOp::Neg, gen_int(depth - 1)});
      case 3: return call(chance(0.5) ? "abs" : "sign", list(gen_int(depth - 1)));
      case 4: {
        if (chance(0.5)) return call(chance(0.5) ? "min" : "max", list(gen_int(depth - 1), gen_int(depth - 1)));
        std::vector<ExprPtr> a = list(gen_int(depth - 1), gen_int(depth - 1));
        a.push_back(gen_int(depth - 1));
        return call("clip", std::move(a));
      }
      case 5: {
        if (opt_.arrays && chance(0.3)) {
          uint32_t n = std::min<uint32_t>(vector_length(), 16);
          if (chance(0.5)) return call("count", list(gen_mask(n, depth - 1)));
          return call(chance(0.5) ? "argmin" : "argmax", list(gen_vector(n, depth - 1)));
        }
        return call("int", list(chance(0.8) ? gen_float(depth - 1) : gen_bool(depth - 1)));
      }
      default: return conditional(Type::int_(), depth);
    }
  }

  ExprPtr gen_bool(int depth) {
    if (depth <= 0 || chance(0.2)) {
      if (const Var* v = any_var(Type::bool_()); v && chance(0.6)) return name(v->name);
      return node(BoolLit{chance(0.5)});
    }
    switch (pick(0, 4)) {
      case 0: case 1: {
        Compare c;
        bool bools = chance(0.15);
        std::size_t n = chance(0.3) ? 3 : 2;
        for (std::size_t k = 0; k < n; ++k) c.operands.push_back(bools ? gen_bool(depth - 1) : gen_float(depth - 1));
        for (std::size_t k = 0; k + 1 < n; ++k) {
          c.ops.push_back(bools ? (chance(0.5) ? CompareOp::Eq : CompareOp::Ne)
                                : static_cast<CompareOp>(pick(0, 5)));
        }
        return node(std::move(c));
      }
      case 2: return node(Binary{chance(0.5) ? BinaryOp::And : BinaryOp::Or, gen_bool(depth - 1), gen_bool(depth - 1)});
      case 3: {
        if (opt_.arrays && chance(0.3)) {
          uint32_t n = std::min<uint32_t>(vector_length(), 16);
          if (chance(0.3)) return node(Index{gen_mask(n, depth - 1), int_lit(pick(0, static_cast<int>(n) - 1))});
          return call(chance(0.5) ? "any" : "all", list(gen_mask(n, depth - 1)));
        }
        return node(Unary{UnaryOp::Not, gen_bool(depth - 1)});
      }
      default: return conditional(Type::bool_(), depth);
    }
  }

  // A mask bool[n].
  ExprPtr gen_mask(uint32_t n, int depth) {
    int r = depth <= 0 ? 0 : pick(0, 5);
    if (r <= 1) {  // an elementwise comparison; a scalar side broadcasts
      Compare c;
      c.operands.push_back(gen_vector(n, depth - 1));
      c.operands.push_back(chance(0.5) ? gen_float(depth - 1) : gen_vector(n, depth - 1));
      c.ops.push_back(static_cast<CompareOp>(pick(0, 5)));
      return node(std::move(c));
    }
    if (r == 2) {
      return node(Binary{chance(0.5) ? BinaryOp::And : BinaryOp::Or, gen_mask(n, depth - 1),
                         chance(0.3) ? gen_bool(depth - 1) : gen_mask(n, depth - 1)});
    }
    if (r == 3) return node(Unary{UnaryOp::Not, gen_mask(n, depth - 1)});
    if (r == 4 && static_cast<int>(n) <= opt_.max_literal_vector) {
      VectorLit lit;
      for (uint32_t k = 0; k < n; ++k) lit.elements.push_back(gen_bool(depth - 1));
      return node(std::move(lit));
    }
    Compare c;  // masks compared with each other
    c.operands.push_back(gen_mask(n, depth - 1));
    c.operands.push_back(gen_mask(n, depth - 1));
    c.ops.push_back(chance(0.5) ? CompareOp::Eq : CompareOp::Ne);
    return node(std::move(c));
  }

  // A float[rows, cols].
  ExprPtr gen_matrix(uint32_t rows, uint32_t cols, int depth) {
    int r = depth <= 0 ? pick(0, 1) : pick(0, 7);
    switch (r) {
      case 0: return call("reshape", list(gen_vector(rows * cols, depth - 1), int_lit(rows), int_lit(cols)));
      case 1: {
        VectorLit lit;
        for (uint32_t k = 0; k < rows; ++k) lit.elements.push_back(gen_vector(cols, depth - 1));
        return node(std::move(lit));
      }
      case 2: {  // a row, a scalar or a matrix with a matrix
        static const BinaryOp ops[] = {BinaryOp::Add, BinaryOp::Sub, BinaryOp::Mul, BinaryOp::Div};
        int shape = pick(0, 2);
        ExprPtr b = shape == 0 ? gen_vector(cols, depth - 1) : shape == 1 ? gen_float(depth - 1)
                                                                           : gen_matrix(rows, cols, depth - 1);
        return chance(0.5) ? node(Binary{one_of(ops), gen_matrix(rows, cols, depth - 1), std::move(b)})
                           : node(Binary{one_of(ops), std::move(b), gen_matrix(rows, cols, depth - 1)});
      }
      case 3: return call(function(opt_.unary_math, kUnaryMath), list(gen_matrix(rows, cols, depth - 1)));
      case 4: {
        if (rows == 3 && cols == 3) return call("quat_to_matrix", list(gen_vector(4, depth - 1)));
        if (cols == 3) return call("transform", list(gen_vector(7, depth - 1), gen_matrix(rows, 3, depth - 1)));
        return gen_matrix(rows, cols, depth - 1);
      }
      case 5: {  // rows of a taller matrix
        uint32_t more = rows + static_cast<uint32_t>(pick(1, 2));
        uint32_t lo = static_cast<uint32_t>(pick(0, static_cast<int>(more - rows)));
        return node(Slice{gen_matrix(more, cols, depth - 1), int_lit(lo), int_lit(lo + rows), nullptr});
      }
      case 6: {
        Call c{chance(0.5) ? "where" : "clip", {}, {}, {}};
        if (c.callee == "where") {
          c.args = list(gen_matrix_mask(rows, cols, depth - 1), gen_matrix(rows, cols, depth - 1), gen_float(depth - 1));
        } else {
          c.args = list(gen_matrix(rows, cols, depth - 1), gen_float(depth - 1), gen_vector(cols, depth - 1));
        }
        return node(std::move(c));
      }
      default: return conditional_matrix(rows, cols, depth);
    }
  }

  ExprPtr gen_matrix_mask(uint32_t rows, uint32_t cols, int depth) {
    Compare c;
    c.operands.push_back(gen_matrix(rows, cols, depth - 1));
    c.operands.push_back(chance(0.5) ? gen_float(depth - 1) : gen_vector(cols, depth - 1));
    c.ops.push_back(static_cast<CompareOp>(pick(0, 5)));
    return node(std::move(c));
  }

  ExprPtr conditional_matrix(uint32_t rows, uint32_t cols, int depth) {
    Conditional c;
    c.conditions.push_back(gen_bool(depth - 1));
    c.values.push_back(gen_matrix(rows, cols, depth - 1));
    c.otherwise = gen_matrix(rows, cols, depth - 1);
    return node(std::move(c));
  }

  static ExprPtr axis_call(std::string callee, ExprPtr m, int axis) {
    Call c{std::move(callee), {}, {}, {}};
    c.args.push_back(std::move(m));
    c.keywords.push_back(Keyword{"axis", {}, int_lit(axis)});
    return node(std::move(c));
  }

  // A scalar read from a matrix: a whole reduction or one element.
  ExprPtr matrix_scalar(int depth) {
    uint32_t rows = static_cast<uint32_t>(pick(1, 3)), cols = static_cast<uint32_t>(pick(1, 4));
    if (chance(0.5)) return call(one_of(kReductions), list(gen_matrix(rows, cols, depth - 1)));
    return node(MatrixSubscript{gen_matrix(rows, cols, depth - 1), int_lit(pick(0, static_cast<int>(rows) - 1)),
                                int_lit(pick(-static_cast<int>(cols), static_cast<int>(cols) - 1))});
  }

  // A float[n] read from a matrix: a row, a column, or a reduction along an axis.
  ExprPtr matrix_vector(uint32_t n, int depth) {
    uint32_t other = static_cast<uint32_t>(pick(1, 3));
    switch (pick(0, 3)) {
      case 0: return node(Index{gen_matrix(other, n, depth - 1), int_lit(pick(0, static_cast<int>(other) - 1))});
      case 1: {
        ExprPtr all = node(Range{nullptr, nullptr, nullptr});
        return node(MatrixSubscript{gen_matrix(n, other, depth - 1), std::move(all),
                                    int_lit(pick(0, static_cast<int>(other) - 1))});
      }
      case 2: return axis_call(one_of(kReductions), gen_matrix(n, other, depth - 1), chance(0.5) ? 1 : -1);
      default: return axis_call(one_of(kReductions), gen_matrix(other, n, depth - 1), chance(0.5) ? 0 : -2);
    }
  }

  // where, with_element and float of a mask, giving a float[n].
  ExprPtr array_vector(uint32_t n, int depth) {
    switch (pick(0, 2)) {
      case 0: {
        ExprPtr other = chance(0.5) ? gen_float(depth - 1) : gen_vector(n, depth - 1);
        return call("where", list(gen_mask(n, depth - 1), gen_vector(n, depth - 1), std::move(other)));
      }
      case 1: {
        int64_t i = pick(-static_cast<int>(n), static_cast<int>(n) - 1);
        return call("with_element", list(gen_vector(n, depth - 1), int_lit(i), gen_float(depth - 1)));
      }
      default: return call("float", list(gen_mask(n, depth - 1)));
    }
  }

  ExprPtr vector_leaf(uint32_t n) {
    std::vector<const Var*> exact = vars_of(Type::vector(n));
    if (!exact.empty() && chance(0.6)) {
      return name(exact[static_cast<std::size_t>(pick(0, static_cast<int>(exact.size()) - 1))]->name);
    }
    for (const Var& v : scope_) {
      if (v.type.is_vector() && v.type.length > n && chance(0.5)) {
        int64_t step = opt_.geometry && v.type.length >= 2 * n && chance(0.3) ? 2 : 1;  // a strided slice
        int64_t start = pick(0, static_cast<int>(v.type.length - (n - 1) * step - 1));
        ExprPtr hi = int_lit(start + (n - 1) * step + 1);
        return node(Slice{name(v.name), int_lit(start), std::move(hi), step > 1 ? int_lit(step) : nullptr});
      }
    }
    if (static_cast<int>(n) <= opt_.max_literal_vector) {
      VectorLit lit;
      for (uint32_t k = 0; k < n; ++k) lit.elements.push_back(float_leaf());
      return node(std::move(lit));
    }
    return node(Call{"clip", {}, [&] {  // broadcast a scalar through an elementwise call
      std::vector<ExprPtr> a;
      a.push_back(node(Binary{BinaryOp::Mul, float_leaf(), vector_of_length(n)}));
      a.push_back(float_lit(-1e300));
      a.push_back(float_lit(1e300));
      return a;
    }(), {}});
  }

  // A vector of length n built from an input that is at least that long.
  ExprPtr vector_of_length(uint32_t n) {
    for (const Var& v : scope_) {
      if (v.type.is_vector() && v.type.length >= n) {
        return v.type.length == n ? name(v.name)
                                  : node(Slice{name(v.name), int_lit(0), int_lit(static_cast<int64_t>(n)), nullptr});
      }
    }
    VectorLit lit;
    for (uint32_t k = 0; k < n; ++k) lit.elements.push_back(float_lit(0.0));
    return node(std::move(lit));
  }

  // A geometry built-in giving a float[n].
  ExprPtr geometric_vector(uint32_t n, int depth) {
    if (n == 3 && chance(0.5)) {
      if (chance(0.5)) return call("cross", list(gen_vector(3, depth - 1), gen_vector(3, depth - 1)));
      return call("quat_rotate", list(gen_vector(4, depth - 1), gen_vector(3, depth - 1)));
    }
    if (n == 4 && chance(0.5)) {
      if (chance(0.5)) return call("quat_conj", list(gen_vector(4, depth - 1)));
      return call("quat_mul", list(gen_vector(4, depth - 1), gen_vector(4, depth - 1)));
    }
    return call("normalize", list(gen_vector(n, depth - 1)));
  }

  ExprPtr gen_vector(uint32_t n, int depth) {
    if (depth <= 0 || chance(0.3)) return vector_leaf(n);
    if (opt_.geometry && chance(0.1)) return geometric_vector(n, depth);
    if (opt_.arrays && n <= 16 && chance(0.12)) return chance(0.5) ? matrix_vector(n, depth) : array_vector(n, depth);
    switch (pick(0, 5)) {
      case 0: case 1: {
        static const BinaryOp ops[] = {BinaryOp::Add, BinaryOp::Sub, BinaryOp::Mul, BinaryOp::Div,
                                       BinaryOp::FloorDiv, BinaryOp::Mod, BinaryOp::Pow};
        BinaryOp op = one_of(ops);
        int shape = pick(0, 2);  // vector op vector, vector op scalar, scalar op vector
        ExprPtr a = shape == 2 ? gen_float(depth - 1) : gen_vector(n, depth - 1);
        ExprPtr b = shape == 1 ? (op == BinaryOp::Pow && chance(0.5) ? int_lit(2) : gen_float(depth - 1))
                               : gen_vector(n, depth - 1);
        return node(Binary{op, std::move(a), std::move(b)});
      }
      case 2: return node(Unary{UnaryOp::Neg, gen_vector(n, depth - 1)});
      case 3: return call(function(opt_.unary_math, kUnaryMath), list(gen_vector(n, depth - 1)));
      case 4: {
        ExprPtr a = gen_vector(n, depth - 1);
        ExprPtr b = chance(0.5) ? gen_float(depth - 1) : gen_vector(n, depth - 1);
        return call(function(opt_.binary_math, kBinaryMath), list(std::move(a), std::move(b)));
      }
      default: return conditional(Type::vector(n), depth);
    }
  }
};

}  // namespace

syntax::Program random_program(const Schema& schema, uint64_t seed, const GeneratorOptions& options) {
  return Generator(schema, seed, options).run();
}

}  // namespace rv
