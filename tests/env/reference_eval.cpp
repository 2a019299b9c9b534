#include "tests/env/reference_eval.h"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "compiler/diagnostics/render.h"
#include "compiler/frontend.h"
#include "envs/schemas.h"

namespace rv::test {

namespace {

using checked::Expr;
using checked::Op;
using Value = std::vector<double>;

struct Evaluator {
  const checked::Program& program;
  std::span<const double> vars;
  std::vector<Value> locals;

  Value unary(const Expr& e, double (*f)(double)) {
    Value v = eval(*e.args[0]);
    for (double& x : v) x = f(x);
    return v;
  }
  Value binary(const Expr& e, double (*f)(double, double)) {
    Value a = eval(*e.args[0]), b = eval(*e.args[1]);
    std::size_t n = std::max(a.size(), b.size());
    Value out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = f(a[a.size() == 1 ? 0 : i], b[b.size() == 1 ? 0 : i]);
    return out;
  }
  Value call(const Expr& e) {
    using B = BuiltinId;
    switch (e.builtin) {
      case B::Exp: return unary(e, [](double x) { return std::exp(x); });
      case B::Abs: return unary(e, [](double x) { return std::fabs(x); });
      case B::Sqrt: return unary(e, [](double x) { return std::sqrt(x); });
      default: break;
    }
    Value v = eval(*e.args[0]);
    double n = static_cast<double>(v.size());
    double sum = std::accumulate(v.begin(), v.end(), 0.0);
    double sq = 0, var = 0;
    for (double x : v) sq += x * x, var += (x - sum / n) * (x - sum / n);
    switch (e.builtin) {
      case B::Sum: return {sum};
      case B::Mean: return {sum / n};
      case B::Norm: return {std::sqrt(sq)};
      case B::Std: return {std::sqrt(var / n)};
      default: throw std::logic_error("reference evaluator: unsupported built-in");
    }
  }
  Value eval(const Expr& e) {
    switch (e.op) {
      case Op::Const:
        return {e.type.is_bool() ? (e.bvalue ? 1.0 : 0.0) : e.type.kind == ScalarKind::Int ? double(e.ivalue) : e.fvalue};
      case Op::Input: return Value(vars.begin() + e.slot, vars.begin() + e.slot + e.type.width());
      case Op::Local: return locals.at(e.local);
      case Op::Neg: return unary(e, [](double x) { return -x; });
      case Op::Not: return unary(e, [](double x) { return x == 0.0 ? 1.0 : 0.0; });
      case Op::Add: return binary(e, [](double a, double b) { return a + b; });
      case Op::Sub: return binary(e, [](double a, double b) { return a - b; });
      case Op::Mul: return binary(e, [](double a, double b) { return a * b; });
      case Op::Div: return binary(e, [](double a, double b) { return a / b; });
      case Op::Pow: return binary(e, [](double a, double b) { return std::pow(a, b); });
      case Op::And: return binary(e, [](double a, double b) { return a != 0 && b != 0 ? 1.0 : 0.0; });
      case Op::Or: return binary(e, [](double a, double b) { return a != 0 || b != 0 ? 1.0 : 0.0; });
      case Op::Lt: return binary(e, [](double a, double b) { return a < b ? 1.0 : 0.0; });
      case Op::Le: return binary(e, [](double a, double b) { return a <= b ? 1.0 : 0.0; });
      case Op::Gt: return binary(e, [](double a, double b) { return a > b ? 1.0 : 0.0; });
      case Op::Ge: return binary(e, [](double a, double b) { return a >= b ? 1.0 : 0.0; });
      case Op::Eq: return binary(e, [](double a, double b) { return a == b ? 1.0 : 0.0; });
      case Op::Ne: return binary(e, [](double a, double b) { return a != b ? 1.0 : 0.0; });
      case Op::Select: return eval(*e.args[0])[0] != 0.0 ? eval(*e.args[1]) : eval(*e.args[2]);
      case Op::Call: return call(e);
      case Op::Index: return {eval(*e.args[0]).at(e.start)};
      case Op::Slice: {
        Value v = eval(*e.args[0]);
        return Value(v.begin() + e.start, v.begin() + e.start + e.type.length);
      }
      case Op::Broadcast: return Value(e.type.length, eval(*e.args[0])[0]);
      case Op::IntToFloat: return eval(*e.args[0]);
      case Op::MakeVector: {
        Value out;
        for (const auto& a : e.args) out.push_back(eval(*a)[0]);
        return out;
      }
      default: throw std::logic_error(std::string("reference evaluator: unsupported op ") + checked::op_name(e.op));
    }
  }
};

}  // namespace

checked::Program check_program(const std::string& name, const std::string& text) {
  FrontendResult r = check_text(name, text, envs::builtin_schemas());
  if (!r.ok() || !r.checked) {
    throw std::logic_error(name + " does not check:\n" + render_text(r.diags.sorted(), &*r.source, name));
  }
  return std::move(*r.checked);
}

double evaluate(const checked::Program& program, std::span<const double> variables) {
  Evaluator ev{program, variables, {}};
  for (const checked::Local& l : program.locals) ev.locals.push_back(ev.eval(*l.value));
  return ev.eval(*program.total).at(0);
}

}  // namespace rv::test
