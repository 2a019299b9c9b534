#include "runtime/interp/interpreter.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "runtime/semantics.h"

namespace rv {

namespace {

using checked::Expr;
using checked::Op;

// A tagged value: a scalar of one kind, or a float vector.
struct Value {
  ScalarKind kind = ScalarKind::Float;
  double f = 0;
  int64_t i = 0;
  bool b = false;
  std::vector<double> v;  // non-empty exactly for vectors

  static Value of_float(double x) { Value r; r.f = x; return r; }
  static Value of_int(int64_t x) { Value r; r.kind = ScalarKind::Int; r.i = x; return r; }
  static Value of_bool(bool x) { Value r; r.kind = ScalarKind::Bool; r.b = x; return r; }
  static Value of_vector(std::vector<double> x) { Value r; r.v = std::move(x); return r; }
  bool is_vector() const { return !v.empty(); }
};

double float_op(Op op, double a, double b) {
  switch (op) {
    case Op::Add: return a + b;
    case Op::Sub: return a - b;
    case Op::Mul: return a * b;
    case Op::Div: return a / b;
    case Op::FloorDiv: return sem::floor_div(a, b);
    case Op::Mod: return sem::mod(a, b);
    case Op::Pow: return std::pow(a, b);
    default: throw std::logic_error("float_op");
  }
}

int64_t int_op(Op op, int64_t a, int64_t b) {
  switch (op) {
    case Op::Add: return sem::wrap_add(a, b);
    case Op::Sub: return sem::wrap_sub(a, b);
    case Op::Mul: return sem::wrap_mul(a, b);
    case Op::FloorDiv: return sem::floor_div(a, b);
    case Op::Mod: return sem::mod(a, b);
    default: throw std::logic_error("int_op");
  }
}

double unary_math(BuiltinId id, double x) {
  switch (id) {
    case BuiltinId::Exp: return std::exp(x);
    case BuiltinId::Expm1: return std::expm1(x);
    case BuiltinId::Log: return std::log(x);
    case BuiltinId::Log1p: return std::log1p(x);
    case BuiltinId::Log2: return std::log2(x);
    case BuiltinId::Log10: return std::log10(x);
    case BuiltinId::Sqrt: return std::sqrt(x);
    case BuiltinId::Abs: return std::fabs(x);
    case BuiltinId::Sign: return sem::sign(x);
    case BuiltinId::Tanh: return std::tanh(x);
    case BuiltinId::Sigmoid: return sem::sigmoid(x);
    case BuiltinId::Softplus: return sem::softplus(x);
    case BuiltinId::Relu: return sem::relu(x);
    case BuiltinId::Sin: return std::sin(x);
    case BuiltinId::Cos: return std::cos(x);
    case BuiltinId::Tan: return std::tan(x);
    case BuiltinId::Asin: return std::asin(x);
    case BuiltinId::Acos: return std::acos(x);
    case BuiltinId::Atan: return std::atan(x);
    case BuiltinId::Sinh: return std::sinh(x);
    case BuiltinId::Cosh: return std::cosh(x);
    case BuiltinId::Floor: return std::floor(x);
    case BuiltinId::Ceil: return std::ceil(x);
    case BuiltinId::Round: return sem::round_even(x);
    default: throw std::logic_error("unary_math");
  }
}

double binary_math(BuiltinId id, double a, double b) {
  switch (id) {
    case BuiltinId::Pow: return std::pow(a, b);
    case BuiltinId::Atan2: return std::atan2(a, b);
    case BuiltinId::Hypot: return std::hypot(a, b);
    case BuiltinId::Min: return sem::min(a, b);
    case BuiltinId::Max: return sem::max(a, b);
    default: throw std::logic_error("binary_math");
  }
}

int64_t int_math(BuiltinId id, const std::vector<int64_t>& a) {
  switch (id) {
    case BuiltinId::Abs: return sem::abs(a[0]);
    case BuiltinId::Sign: return sem::sign(a[0]);
    case BuiltinId::Min: return sem::min(a[0], a[1]);
    case BuiltinId::Max: return sem::max(a[0], a[1]);
    case BuiltinId::Clip: return sem::clip(a[0], a[1], a[2]);
    default: throw std::logic_error("int_math");
  }
}

double reduce(BuiltinId id, const std::vector<double>& v) {
  auto n = static_cast<uint32_t>(v.size());
  switch (id) {
    case BuiltinId::Sum: return sem::sum(v.data(), n);
    case BuiltinId::Mean: return sem::mean(v.data(), n);
    case BuiltinId::Prod: return sem::prod(v.data(), n);
    case BuiltinId::Std: return sem::std_dev(v.data(), n);
    case BuiltinId::Var: return sem::var(v.data(), n);
    case BuiltinId::Norm: return sem::norm(v.data(), n);
    case BuiltinId::MinOf: return sem::min_of(v.data(), n);
    case BuiltinId::MaxOf: return sem::max_of(v.data(), n);
    default: throw std::logic_error("reduce");
  }
}

class Evaluator {
 public:
  Evaluator(const checked::Program& p, std::span<const double> slots)
      : program_(p), slots_(slots), locals_(p.locals.size()) {}

  void run(std::span<double> out) {
    for (std::size_t k = 0; k < program_.locals.size(); ++k) {
      locals_[k] = eval(*program_.locals[k].value);
    }
    out[0] = eval(*program_.total).f;
    for (std::size_t c = 0; c < program_.components.size(); ++c) {
      out[1 + c] = locals_[program_.components[c].local].f;
    }
  }

 private:
  const checked::Program& program_;
  std::span<const double> slots_;
  std::vector<Value> locals_;

  Value eval(const Expr& e) {
    switch (e.op) {
      case Op::Const:
        if (e.type.kind == ScalarKind::Bool) return Value::of_bool(e.bvalue);
        if (e.type.kind == ScalarKind::Int) return Value::of_int(e.ivalue);
        return Value::of_float(e.fvalue);
      case Op::Input: return input(e);
      case Op::Local: return locals_[e.local];
      case Op::Neg: return negate(eval(*e.args[0]));
      case Op::Not: return Value::of_bool(!eval(*e.args[0]).b);
      case Op::And: case Op::Or: {  // both operands are evaluated, as in the JIT
        bool a = eval(*e.args[0]).b;
        bool b = eval(*e.args[1]).b;
        return Value::of_bool(e.op == Op::And ? (a && b) : (a || b));
      }
      case Op::Lt: case Op::Le: case Op::Gt: case Op::Ge: case Op::Eq: case Op::Ne:
        return compare(e);
      case Op::Select: {
        Value c = eval(*e.args[0]);
        Value a = eval(*e.args[1]);  // both arms are evaluated, as in the JIT
        Value b = eval(*e.args[2]);
        return c.b ? a : b;
      }
      case Op::Call: return call(e);
      case Op::Index: return Value::of_float(eval(*e.args[0]).v[e.start]);
      case Op::Slice: {
        Value base = eval(*e.args[0]);
        auto first = base.v.begin() + e.start;
        return Value::of_vector(std::vector<double>(first, first + e.type.length));
      }
      case Op::MakeVector: {
        std::vector<double> v;
        for (const checked::ExprPtr& a : e.args) v.push_back(eval(*a).f);
        return Value::of_vector(std::move(v));
      }
      case Op::Broadcast: return Value::of_vector(std::vector<double>(e.type.length, eval(*e.args[0]).f));
      case Op::IntToFloat: return Value::of_float(static_cast<double>(eval(*e.args[0]).i));
      default: return arithmetic(e);
    }
  }

  Value input(const Expr& e) {
    if (e.type.is_vector()) {
      auto first = slots_.begin() + e.slot;
      return Value::of_vector(std::vector<double>(first, first + e.type.length));
    }
    double x = slots_[e.slot];
    if (e.type.kind == ScalarKind::Bool) return Value::of_bool(x != 0.0);
    if (e.type.kind == ScalarKind::Int) return Value::of_int(sem::to_int(x));
    return Value::of_float(x);
  }

  static Value negate(Value v) {
    if (v.is_vector()) {
      for (double& x : v.v) x = -x;
      return v;
    }
    if (v.kind == ScalarKind::Int) return Value::of_int(sem::wrap_neg(v.i));
    return Value::of_float(-v.f);
  }

  Value arithmetic(const Expr& e) {
    Value a = eval(*e.args[0]);
    if (e.op == Op::Pow && sem::exponent_is_two(*e.args[1])) {
      if (!a.is_vector()) return Value::of_float(a.f * a.f);
      for (double& x : a.v) x = x * x;
      return a;
    }
    Value b = eval(*e.args[1]);
    if (a.is_vector()) {
      for (std::size_t k = 0; k < a.v.size(); ++k) a.v[k] = float_op(e.op, a.v[k], b.v[k]);
      return a;
    }
    if (e.type.kind == ScalarKind::Int) return Value::of_int(int_op(e.op, a.i, b.i));
    return Value::of_float(float_op(e.op, a.f, b.f));
  }

  Value compare(const Expr& e) {
    Value a = eval(*e.args[0]);
    Value b = eval(*e.args[1]);
    if (a.kind == ScalarKind::Bool) return Value::of_bool(e.op == Op::Eq ? a.b == b.b : a.b != b.b);
    if (a.kind == ScalarKind::Int) {
      switch (e.op) {
        case Op::Lt: return Value::of_bool(a.i < b.i);
        case Op::Le: return Value::of_bool(a.i <= b.i);
        case Op::Gt: return Value::of_bool(a.i > b.i);
        case Op::Ge: return Value::of_bool(a.i >= b.i);
        case Op::Eq: return Value::of_bool(a.i == b.i);
        default: return Value::of_bool(a.i != b.i);
      }
    }
    switch (e.op) {
      case Op::Lt: return Value::of_bool(a.f < b.f);
      case Op::Le: return Value::of_bool(a.f <= b.f);
      case Op::Gt: return Value::of_bool(a.f > b.f);
      case Op::Ge: return Value::of_bool(a.f >= b.f);
      case Op::Eq: return Value::of_bool(a.f == b.f);
      default: return Value::of_bool(a.f != b.f);
    }
  }

  Value call(const Expr& e) {
    std::vector<Value> args;
    for (const checked::ExprPtr& a : e.args) args.push_back(eval(*a));
    switch (e.builtin) {
      case BuiltinId::Sum: case BuiltinId::Mean: case BuiltinId::Prod: case BuiltinId::Std:
      case BuiltinId::Var: case BuiltinId::Norm: case BuiltinId::MinOf: case BuiltinId::MaxOf:
        return Value::of_float(reduce(e.builtin, args[0].v));
      case BuiltinId::Dot:
        return Value::of_float(sem::dot(args[0].v.data(), args[1].v.data(),
                                        static_cast<uint32_t>(args[0].v.size())));
      case BuiltinId::ToFloat:
        return Value::of_float(args[0].kind == ScalarKind::Bool ? (args[0].b ? 1.0 : 0.0) : args[0].f);
      case BuiltinId::ToInt:
        if (args[0].kind == ScalarKind::Bool) return Value::of_int(args[0].b ? 1 : 0);
        return Value::of_int(sem::to_int(args[0].f));
      default: return elementwise(e, args);
    }
  }

  static double apply(BuiltinId id, const std::vector<double>& x) {
    if (x.size() == 1) return unary_math(id, x[0]);
    if (x.size() == 2) return binary_math(id, x[0], x[1]);
    return sem::clip(x[0], x[1], x[2]);  // the only three-argument built-in
  }

  static Value elementwise(const Expr& e, const std::vector<Value>& args) {
    if (e.type.kind == ScalarKind::Int) {
      std::vector<int64_t> ints;
      for (const Value& a : args) ints.push_back(a.i);
      return Value::of_int(int_math(e.builtin, ints));
    }
    std::vector<double> x(args.size());
    if (!e.type.is_vector()) {
      for (std::size_t k = 0; k < args.size(); ++k) x[k] = args[k].f;
      return Value::of_float(apply(e.builtin, x));
    }
    std::vector<double> out(e.type.length);
    for (uint32_t i = 0; i < e.type.length; ++i) {
      for (std::size_t k = 0; k < args.size(); ++k) x[k] = args[k].v[i];
      out[i] = apply(e.builtin, x);
    }
    return Value::of_vector(std::move(out));
  }
};

}  // namespace

void Interpreter::evaluate(std::span<const double> slots, std::span<double> out) const {
  if (slots.size() < program_.slot_count || out.size() < output_count()) {
    throw std::invalid_argument("Interpreter::evaluate: slot or output span too small");
  }
  Evaluator(program_, slots).run(out);
}

}  // namespace rv
