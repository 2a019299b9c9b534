// The geometry built-ins (normalize, cross, angle_between, quat_conj,
// quat_mul, quat_rotate), lowered by the checker to element operations:
// indexing, arithmetic, MakeVector and the existing norm, dot, max, clip and
// acos. No engine knows these functions, so the interpreter, the JIT's step
// and batch entries and every future engine compute them alike by
// construction. Each vector argument is bound to a temporary first, so it is
// computed once however often its elements are read.
#include <fmt/format.h>

#include "compiler/check/checker.h"

namespace rv::check_detail {

using checked::Op;

namespace {

// What each takes: required lengths of its vector arguments (0: any, the
// same for all).
struct Shape {
  uint32_t lengths[2];
};

Shape shape_of(BuiltinId id) {
  switch (id) {
    case BuiltinId::Cross: return {{3, 3}};
    case BuiltinId::QuatConj: return {{4, 0}};
    case BuiltinId::QuatMul: return {{4, 4}};
    case BuiltinId::QuatRotate: return {{4, 3}};
    case BuiltinId::QuatToMatrix: return {{4, 0}};
    default: return {{0, 0}};  // normalize, angle_between: any N
  }
}

// a[i] * b[j] - a[k] * b[l]
ExprPtr cross_term(const NodeBuilder& g, const checked::Expr& a, const checked::Expr& b, uint32_t i, uint32_t j,
                   uint32_t k, uint32_t l) {
  return g.bin(Op::Sub, g.bin(Op::Mul, g.at(a, i), g.at(b, j)), g.bin(Op::Mul, g.at(a, k), g.at(b, l)));
}

ExprPtr cross_of(const NodeBuilder& g, const checked::Expr& a, const checked::Expr& b) {
  std::vector<ExprPtr> e;
  e.push_back(cross_term(g, a, b, 1, 2, 2, 1));
  e.push_back(cross_term(g, a, b, 2, 0, 0, 2));
  e.push_back(cross_term(g, a, b, 0, 1, 1, 0));
  return g.vec(std::move(e));
}

// sum of s_k * a[i_k] * b[j_k] over four terms: one element of a Hamilton product.
ExprPtr hamilton(const NodeBuilder& g, const checked::Expr& p, const checked::Expr& q, const int (&terms)[4][3]) {
  ExprPtr acc;
  for (const auto& t : terms) {
    ExprPtr m = g.bin(Op::Mul, g.at(p, static_cast<uint32_t>(t[1])), g.at(q, static_cast<uint32_t>(t[2])));
    if (!acc) {
      acc = t[0] > 0 ? std::move(m) : make_node(Op::Neg, Type::float_(), m->span, NodeBuilder::one(std::move(m)));
    } else {
      acc = g.bin(t[0] > 0 ? Op::Add : Op::Sub, std::move(acc), std::move(m));
    }
  }
  return acc;
}

ExprPtr quat_mul_of(const NodeBuilder& g, const checked::Expr& p, const checked::Expr& q) {
  static const int w[4][3] = {{1, 0, 0}, {-1, 1, 1}, {-1, 2, 2}, {-1, 3, 3}};
  static const int x[4][3] = {{1, 0, 1}, {1, 1, 0}, {1, 2, 3}, {-1, 3, 2}};
  static const int y[4][3] = {{1, 0, 2}, {-1, 1, 3}, {1, 2, 0}, {1, 3, 1}};
  static const int z[4][3] = {{1, 0, 3}, {1, 1, 2}, {-1, 2, 1}, {1, 3, 0}};
  std::vector<ExprPtr> e;
  for (const auto* t : {&w, &x, &y, &z}) e.push_back(hamilton(g, p, q, *t));
  return g.vec(std::move(e));
}

}  // namespace

bool Checker::geometry_lengths(const Builtin& b, const std::vector<ExprPtr>& args, const syntax::Call& c) {
  Shape s = shape_of(b.id);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const Type& t = args[i]->type;
    uint32_t want = s.lengths[i] ? s.lengths[i] : (i > 0 ? args[0]->type.length : 0);
    bool fits = t.is_vector() && !t.is_matrix() && !t.is_mask() && (want == 0 || t.length == want);
    if (fits) continue;
    std::string wanted = want ? fmt::format("a float[{}]", want) : "a float[N]";
    diags_.error("RV2003", c.args[i]->span,
                 fmt::format("`{}` takes {} as argument {}; this is a {}", b.name, wanted, i + 1, to_string(t)))
        .note(fmt::format("`{}`: {}", b.signature, b.doc));
    return false;
  }
  return true;
}

namespace {

// The rotation matrix of a unit quaternion, row after row (MuJoCo's mju_quat2Mat).
ExprPtr quat_matrix_of(const NodeBuilder& g, const checked::Expr& q) {
  auto qq = [&](uint32_t i, uint32_t j) { return g.bin(Op::Mul, g.at(q, i), g.at(q, j)); };
  auto diag = [&](int s1, int s2, int s3) {  // q00 + s1 q11 + s2 q22 + s3 q33
    ExprPtr acc = qq(0, 0);
    const int signs[3] = {s1, s2, s3};
    for (uint32_t i = 1; i < 4; ++i) acc = g.bin(signs[i - 1] > 0 ? Op::Add : Op::Sub, std::move(acc), qq(i, i));
    return acc;
  };
  auto twice = [&](uint32_t a, uint32_t b, Op op, uint32_t c, uint32_t d) {  // 2 (q_ab op q_cd)
    return g.bin(Op::Mul, g.num(2.0), g.bin(op, qq(a, b), qq(c, d)));
  };
  std::vector<ExprPtr> e;
  e.push_back(diag(1, -1, -1));
  e.push_back(twice(1, 2, Op::Sub, 0, 3));
  e.push_back(twice(1, 3, Op::Add, 0, 2));
  e.push_back(twice(1, 2, Op::Add, 0, 3));
  e.push_back(diag(-1, 1, -1));
  e.push_back(twice(2, 3, Op::Sub, 0, 1));
  e.push_back(twice(1, 3, Op::Sub, 0, 2));
  e.push_back(twice(2, 3, Op::Add, 0, 1));
  e.push_back(diag(-1, -1, 1));
  ExprPtr m = g.vec(std::move(e));
  m->type = Type::matrix(3, 3);
  return m;
}

}  // namespace

// transform(pose, p): p (a float[3], or each row of a float[N, 3]) rotated by
// the pose's quaternion, then moved by its position.
ExprPtr Checker::transform(std::vector<ExprPtr> args, const syntax::Call& c, SourceSpan span) {
  const Type pose = args[0]->type, points = args[1]->type;
  bool pose_ok = pose == Type::vector(7);
  bool points_ok = points == Type::vector(3) || (points.is_matrix() && !points.is_mask() && points.cols() == 3);
  if (!pose_ok || !points_ok) {
    diags_.error("RV2003", c.args[pose_ok ? 1 : 0]->span,
                 fmt::format("`transform` takes {}; this is a {}",
                             pose_ok ? "a float[3] or a float[N, 3] as argument 2" : "a pose float[7] as argument 1",
                             to_string(pose_ok ? points : pose)))
        .note("`transform(pose, p)`: the pose is (x, y, z, qw, qx, qy, qz), the quaternion w-first");
    return nullptr;
  }
  ExprPtr p = shared_operand(std::move(args[0]));
  ExprPtr q = shared_operand(gather(clone_leaf(*p), {3, 4, 5, 6}, Type::vector(4), span));
  ExprPtr position = shared_operand(gather(clone_leaf(*p), {0, 1, 2}, Type::vector(3), span));
  NodeBuilder g(span);
  ExprPtr pts = shared_operand(std::move(args[1]));
  uint32_t rows = points.is_matrix() ? points.rows : 1;
  std::vector<ExprPtr> out;
  for (uint32_t r = 0; r < rows; ++r) {
    ExprPtr v = shared_operand(gather(clone_leaf(*pts), {3 * r, 3 * r + 1, 3 * r + 2}, Type::vector(3), span));
    ExprPtr moved = g.bin(Op::Add, quat_rotate(*q, *v, span), clone_leaf(*position));
    if (!points.is_matrix()) return moved;
    ExprPtr m = shared_operand(std::move(moved));
    for (uint32_t j = 0; j < 3; ++j) out.push_back(g.at(*m, j));
  }
  ExprPtr result = g.vec(std::move(out));
  result->type = points;
  return result;
}

ExprPtr Checker::geometry(const Builtin& b, std::vector<ExprPtr> args, const syntax::Call& c, SourceSpan span) {
  if (b.id == BuiltinId::Transform) return transform(std::move(args), c, span);
  if (!geometry_lengths(b, args, c)) return nullptr;
  for (ExprPtr& a : args) a = shared_operand(std::move(a));
  NodeBuilder g(span);
  const checked::Expr& a = *args[0];
  uint32_t n = a.type.length;
  switch (b.id) {
    case BuiltinId::Normalize: {
      ExprPtr length = g.call(BuiltinId::Max, Type::float_(),
                              NodeBuilder::two(g.call(BuiltinId::Norm, Type::float_(), NodeBuilder::one(clone_leaf(a))), g.num(1e-12)));
      return g.bin(Op::Div, clone_leaf(a), g.broadcast(std::move(length), n));
    }
    case BuiltinId::Cross: return cross_of(g, a, *args[1]);
    case BuiltinId::QuatConj: {
      std::vector<ExprPtr> e;
      e.push_back(g.at(a, 0));
      for (uint32_t i = 1; i < 4; ++i) e.push_back(make_node(Op::Neg, Type::float_(), span, NodeBuilder::one(g.at(a, i))));
      return g.vec(std::move(e));
    }
    case BuiltinId::QuatMul: return quat_mul_of(g, a, *args[1]);
    case BuiltinId::QuatToMatrix: return quat_matrix_of(g, a);
    case BuiltinId::QuatRotate: return quat_rotate(a, *args[1], span);
    case BuiltinId::AngleBetween: {
      const checked::Expr& v = *args[1];
      ExprPtr d = g.call(BuiltinId::Dot, Type::float_(), NodeBuilder::two(clone_leaf(a), clone_leaf(v)));
      ExprPtr lengths = g.bin(Op::Mul, g.call(BuiltinId::Norm, Type::float_(), NodeBuilder::one(clone_leaf(a))),
                              g.call(BuiltinId::Norm, Type::float_(), NodeBuilder::one(clone_leaf(v))));
      ExprPtr ratio = g.bin(Op::Div, std::move(d), g.call(BuiltinId::Max, Type::float_(),
                                                             NodeBuilder::two(std::move(lengths), g.num(1e-300))));
      std::vector<ExprPtr> clip;
      clip.push_back(std::move(ratio));
      clip.push_back(g.num(-1.0));
      clip.push_back(g.num(1.0));
      return g.call(BuiltinId::Acos, Type::float_(), NodeBuilder::one(g.call(BuiltinId::Clip, Type::float_(), std::move(clip))));
    }
    default: return nullptr;
  }
}

// v + w t + u x t with u = q[1:4], w = q[0] and t = 2 (u x v): the rotation
// of v by the unit quaternion q.
ExprPtr Checker::quat_rotate(const checked::Expr& q, const checked::Expr& v, SourceSpan span) {
  NodeBuilder g(span);
  std::vector<ExprPtr> u_parts;
  for (uint32_t i = 1; i < 4; ++i) u_parts.push_back(g.at(q, i));
  ExprPtr u = shared_operand(g.vec(std::move(u_parts)));
  ExprPtr uxv = cross_of(g, *u, v);
  ExprPtr t = shared_operand(g.bin(Op::Mul, g.broadcast(g.num(2.0), 3), std::move(uxv)));
  ExprPtr wt = g.bin(Op::Mul, g.broadcast(g.at(q, 0), 3), clone_leaf(*t));
  ExprPtr uxt = cross_of(g, *u, *t);
  return g.bin(Op::Add, g.bin(Op::Add, clone_leaf(v), std::move(wt)), std::move(uxt));
}

}  // namespace rv::check_detail
