#include "compiler/export/python_expr.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <unordered_map>


namespace rv::pyexport {

namespace {

using checked::Expr;
using checked::Op;

// A subtree this high is written into a temporary, so no Python line nests
// deeper than twice this many operations.
constexpr int kSpillHeight = 16;

// The engines compute `x ** 2` as x * x (runtime/semantics.h): an exponent
// that is the constant 2, possibly converted or broadcast.
bool squares(const Expr& exponent) {
  const Expr* e = &exponent;
  while ((e->op == Op::IntToFloat || e->op == Op::Broadcast) && e->args.size() == 1) e = e->args[0].get();
  if (e->op != Op::Const) return false;
  return e->type.kind == ScalarKind::Int ? e->ivalue == 2 : e->fvalue == 2.0;
}

int height(const Expr& e) {
  int h = 0;
  for (const checked::ExprPtr& a : e.args) h = std::max(h, height(*a));
  return h + 1;
}

// `s` without one pair of parentheses around all of it.
std::string unwrapped(std::string s) {
  if (s.size() > 2 && s.front() == '(' && s.back() == ')') {
    int depth = 0;
    bool outer = true;
    for (std::size_t k = 0; k + 1 < s.size(); ++k) {
      depth += s[k] == '(' ? 1 : s[k] == ')' ? -1 : 0;
      if (depth == 0) outer = false;
    }
    if (outer) s = s.substr(1, s.size() - 2);
  }
  return s;
}


// Arguments of a call: none needs its own parentheses.
std::string join(const std::vector<std::string>& parts) {
  std::string out;
  for (std::size_t k = 0; k < parts.size(); ++k) out += (k ? ", " : "") + unwrapped(parts[k]);
  return out;
}

const char* compare_operator(Op op) {
  switch (op) {
    case Op::Lt: return " < ";
    case Op::Le: return " <= ";
    case Op::Gt: return " > ";
    case Op::Ge: return " >= ";
    case Op::Eq: return " == ";
    default: return " != ";
  }
}

struct MathName {
  BuiltinId id;
  const char* numpy;
  const char* torch;
  const char* python;  // starting with '_': a helper
};

// Float built-ins that are one library call (or helper) per element.
const MathName kMath[] = {
    {BuiltinId::Exp, "np.exp", "torch.exp", "_exp"},
    {BuiltinId::Expm1, "np.expm1", "torch.expm1", "_expm1"},
    {BuiltinId::Log, "np.log", "torch.log", "_log"},
    {BuiltinId::Log1p, "np.log1p", "_log1p", "_log1p"},
    {BuiltinId::Log2, "np.log2", "torch.log2", "_log2"},
    {BuiltinId::Log10, "np.log10", "torch.log10", "_log10"},
    {BuiltinId::Sqrt, "np.sqrt", "torch.sqrt", "_sqrt"},
    {BuiltinId::Abs, "np.abs", "torch.abs", "math.fabs"},
    {BuiltinId::Sign, "_sign", "_sign", "_sign"},
    {BuiltinId::Tanh, "np.tanh", "torch.tanh", "math.tanh"},
    {BuiltinId::Sigmoid, "_sigmoid", "_sigmoid", "_sigmoid"},
    {BuiltinId::Softplus, "_softplus", "_softplus", "_softplus"},
    {BuiltinId::Sin, "np.sin", "torch.sin", "_sin"},
    {BuiltinId::Cos, "np.cos", "torch.cos", "_cos"},
    {BuiltinId::Tan, "np.tan", "_tan", "_tan"},
    {BuiltinId::Asin, "np.arcsin", "torch.asin", "_asin"},
    {BuiltinId::Acos, "np.arccos", "torch.acos", "_acos"},
    {BuiltinId::Atan, "np.arctan", "torch.atan", "math.atan"},
    {BuiltinId::Sinh, "np.sinh", "_sinh", "_sinh"},
    {BuiltinId::Cosh, "np.cosh", "_cosh", "_cosh"},
    {BuiltinId::Floor, "np.floor", "torch.floor", "_floor"},
    {BuiltinId::Ceil, "np.ceil", "torch.ceil", "_ceil"},
    {BuiltinId::Round, "np.round", "torch.round", "_round"},
    {BuiltinId::Pow, "np.power", "torch.pow", "_pow"},
    {BuiltinId::Atan2, "np.arctan2", "torch.atan2", "math.atan2"},
    {BuiltinId::Hypot, "np.hypot", "torch.hypot", "math.hypot"},
    {BuiltinId::Min, "_min", "_min", "_min"},
    {BuiltinId::Max, "_max", "_max", "_max"},
    {BuiltinId::Clip, "_clip", "_clip", "_clip"},
};

const char* reduction_helper(BuiltinId id) {
  switch (id) {
    case BuiltinId::Sum: return "_sum";
    case BuiltinId::Mean: return "_mean";
    case BuiltinId::Prod: return "_prod";
    case BuiltinId::Std: return "_std";
    case BuiltinId::Var: return "_var";
    case BuiltinId::Norm: return "_norm";
    case BuiltinId::MinOf: return "_min_of";
    case BuiltinId::MaxOf: return "_max_of";
    case BuiltinId::Dot: return "_dot";
    default: return nullptr;
  }
}

// Operators numpy and torch apply to a Python number beside an array.
bool takes_python_number(Op op) {
  switch (op) {
    case Op::Add: case Op::Sub: case Op::Mul: case Op::Div: case Op::FloorDiv:
    case Op::Lt: case Op::Le: case Op::Gt: case Op::Ge: case Op::Eq: case Op::Ne:
    case Op::And: case Op::Or:
      return true;
    default:
      return false;
  }
}

}  // namespace

std::string python_float(double x) {
  if (std::isnan(x)) return "math.nan";
  if (std::isinf(x)) return x > 0 ? "math.inf" : "(-math.inf)";
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, end);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return std::signbit(x) ? "(" + s + ")" : s;
}

bool ExprWriter::is_array(const Expr& e) const {
  switch (e.op) {
    case Op::Input: case Op::MakeVector: case Op::Broadcast: return true;
    case Op::Const: return false;
    case Op::Local: return ctx_.local_is_array[e.local];
    default:
      for (const checked::ExprPtr& a : e.args) {
        if (is_array(*a)) return true;
      }
      return false;
  }
}

std::string ExprWriter::write(const Expr& e, std::vector<std::string>& pending) {
  pending_ = &pending;
  return unwrapped(node(e));
}

std::string ExprWriter::write_value(const Expr& e, std::vector<std::string>& pending) {
  pending_ = &pending;
  if (e.op == Op::Const && batch()) return constant(e, true);
  return write(e, pending);
}

std::string ExprWriter::constant(const Expr& e, bool lifted) const {
  std::string text;
  const char* numpy_type = "np.float64";
  const char* torch_type = "torch.float64";
  if (e.type.kind == ScalarKind::Bool) {
    text = e.bvalue ? "True" : "False";
    numpy_type = "np.bool_";
    torch_type = "torch.bool";
  } else if (e.type.kind == ScalarKind::Int) {
    text = e.ivalue < 0 ? "(" + std::to_string(e.ivalue) + ")" : std::to_string(e.ivalue);
    numpy_type = "np.int64";
    torch_type = "torch.int64";
  } else {
    text = python_float(e.fvalue);
  }
  if (!lifted || !batch()) return text;
  if (ctx_.flavour == PythonFlavour::Numpy) return std::string(numpy_type) + "(" + text + ")";
  return "torch.tensor(" + text + ", dtype=" + torch_type + ")";
}

std::string ExprWriter::input(const Expr& e) const {
  const std::vector<checked::Input>& inputs = ctx_.program->inputs;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    if (inputs[k].slot == e.slot && inputs[k].type.width() == e.type.width()) return ctx_.input_names[k];
  }
  for (std::size_t k = 0; k < inputs.size(); ++k) {  // a part of a wider input
    const checked::Input& in = inputs[k];
    if (!in.type.is_vector() || e.slot < in.slot || e.slot + e.type.width() > in.slot + in.type.width()) continue;
    uint32_t at = e.slot - in.slot;
    std::string cols = batch() ? ":, " : "";
    if (e.type.is_scalar()) return ctx_.input_names[k] + "[" + cols + std::to_string(at) + "]";
    return ctx_.input_names[k] + "[" + cols + std::to_string(at) + ":" + std::to_string(at + e.type.length) + "]";
  }
  throw std::logic_error("export: input slot " + std::to_string(e.slot) + " is no declared input");
}

std::string ExprWriter::arg(const Expr& e, std::size_t k) {
  const Expr& child = *e.args[k];
  if (child.op == Op::Const) {
    bool lift = false;
    if (batch() && e.op != Op::MakeVector && e.op != Op::Broadcast) {
      bool sibling_array = false;
      for (const checked::ExprPtr& a : e.args) sibling_array = sibling_array || is_array(*a);
      lift = !sibling_array;
      // torch computes `number / tensor` as reciprocal times number: lift numerators too.
      bool torch_division = e.op == Op::Div || e.op == Op::FloorDiv;
      if (ctx_.flavour == PythonFlavour::Torch && (!takes_python_number(e.op) || torch_division)) lift = true;
    }
    return constant(child, lift);
  }
  std::string text = node(child);
  if (child.op != Op::Local && child.op != Op::Input && height(child) % kSpillHeight == 0) {
    std::string name = "_t" + std::to_string(temp_count_++);
    pending_->push_back(name + " = " + text);
    return name;
  }
  return text;
}

std::string ExprWriter::lib(const char* numpy, const char* torch, const std::string& python) const {
  switch (ctx_.flavour) {
    case PythonFlavour::Numpy: return numpy;
    case PythonFlavour::Torch: return torch;
    case PythonFlavour::Python: return python;
  }
  return python;
}

std::string ExprWriter::helper(const std::string& name, const std::vector<std::string>& a) {
  if (name.rfind("_", 0) == 0) helpers_.insert(name);
  return name + "(" + join(a) + ")";
}

std::string ExprWriter::node(const Expr& e) {
  if (e.op == Op::Const) return constant(e, false);
  if (e.op == Op::Input) return input(e);
  if (e.op == Op::Local) return ctx_.local_names[e.local];
  if (e.op == Op::Pow && squares(*e.args[1])) {
    std::vector<std::string> base{arg(e, 0)};
    if (!batch() && e.type.is_vector()) return "[" + helper("_sq", {"_a"}) + " for _a in " + base[0] + "]";
    return helper("_sq", base);
  }
  std::vector<std::string> a;
  for (std::size_t k = 0; k < e.args.size(); ++k) a.push_back(arg(e, k));
  switch (e.op) {
    case Op::Not: return batch() ? "(~" + a[0] + ")" : "(not " + a[0] + ")";
    case Op::And: return "(" + a[0] + (batch() ? " & " : " and ") + a[1] + ")";
    case Op::Or: return "(" + a[0] + (batch() ? " | " : " or ") + a[1] + ")";
    case Op::Lt: case Op::Le: case Op::Gt: case Op::Ge: case Op::Eq: case Op::Ne:
      return "(" + a[0] + compare_operator(e.op) + a[1] + ")";
    case Op::Select: return select(e, a);
    case Op::Call: return call(e, a);
    case Op::Index: return a[0] + "[" + (batch() ? ":, " : "") + std::to_string(e.start) + "]";
    case Op::Slice:
      return a[0] + "[" + (batch() ? ":, " : "") + std::to_string(e.start) + ":" +
             std::to_string(e.start + e.type.length) + "]";
    case Op::MakeVector:
      if (!batch()) return "[" + join(a) + "]";
      a.insert(a.begin(), "_n");
      return helper("_vec", a);
    case Op::Broadcast:
      if (!batch()) return "([" + a[0] + "] * " + std::to_string(e.type.length) + ")";
      return helper("_rep", {a[0], std::to_string(e.type.length), "_n"});
    case Op::IntToFloat: return to_float(a[0]);
    default: return per_element(e, a, &ExprWriter::scalar_arith);
  }
}

std::string ExprWriter::to_float(const std::string& a) const {
  return lib("np.asarray(", "torch.as_tensor(", "float(") + a +
         lib(", dtype=np.float64)", ", dtype=torch.float64)", ")");
}

std::string ExprWriter::per_element(const Expr& e, const std::vector<std::string>& a,
                                    std::string (ExprWriter::*scalar)(const Expr&, const std::vector<std::string>&)) {
  if (batch() || !e.type.is_vector()) return (this->*scalar)(e, a);
  static const char* const names[] = {"_a", "_b", "_c"};
  std::vector<std::string> elems;
  for (std::size_t k = 0; k < a.size(); ++k) elems.push_back(names[k]);
  std::string scalar_text = (this->*scalar)(e, elems);
  if (a.size() == 1) return "[" + scalar_text + " for _a in " + a[0] + "]";
  return "[" + scalar_text + " for " + join(elems) + " in zip(" + join(a) + ")]";
}

std::string ExprWriter::scalar_arith(const Expr& e, const std::vector<std::string>& a) {
  bool is_int = e.type.kind == ScalarKind::Int;
  bool wrap = is_int && !batch();
  auto wrapped = [&](const std::string& s) { return wrap ? helper("_wrap", {s}) : "(" + s + ")"; };
  switch (e.op) {
    case Op::Neg: return wrapped("-" + a[0]);
    case Op::Add: return wrapped(a[0] + " + " + a[1]);
    case Op::Sub: return wrapped(a[0] + " - " + a[1]);
    case Op::Mul: return wrapped(a[0] + " * " + a[1]);
    case Op::Div: return batch() ? "(" + a[0] + " / " + a[1] + ")" : helper("_div", a);
    case Op::FloorDiv:
      if (is_int) return helper("_ifloordiv", a);
      if (batch()) return lib("np.floor(", "torch.floor(", "") + a[0] + " / " + a[1] + ")";
      return helper("_floor", {helper("_div", a)});
    case Op::Mod: return helper(is_int ? "_imod" : "_mod", a);
    case Op::Pow: return scalar_math(BuiltinId::Pow, false, a);
    default: throw std::logic_error(std::string("export: unexpected operation ") + checked::op_name(e.op));
  }
}

std::string ExprWriter::select(const Expr& e, const std::vector<std::string>& a) {
  if (!batch()) return "(" + a[1] + " if " + a[0] + " else " + a[2] + ")";
  std::string cond = a[0];
  if (e.type.is_vector()) {
    cond = ctx_.flavour == PythonFlavour::Numpy ? "np.reshape(" + cond + ", (-1, 1))"
                                                : "torch.as_tensor(" + cond + ").reshape(-1, 1)";
  }
  return lib("np.where(", "torch.where(", "") + join({cond, a[1], a[2]}) + ")";
}

std::string ExprWriter::call(const Expr& e, const std::vector<std::string>& a) {
  if (const char* reduce = reduction_helper(e.builtin)) return helper(reduce, a);
  const Type& from = e.args.empty() ? e.type : e.args[0]->type;
  switch (e.builtin) {
    case BuiltinId::Len: return std::to_string(from.rows ? from.rows : from.length);
    case BuiltinId::ToFloat:
      return from.kind == ScalarKind::Float ? a[0] : to_float(a[0]);
    case BuiltinId::ToInt:
      if (from.kind == ScalarKind::Int) return a[0];
      if (from.kind == ScalarKind::Float) return helper("_to_int", a);
      return lib("np.asarray(", "torch.as_tensor(", "int(") + a[0] +
             lib(", dtype=np.int64)", ", dtype=torch.int64)", ")");
    default: return per_element(e, a, &ExprWriter::scalar_call);
  }
}

std::string ExprWriter::scalar_call(const Expr& e, const std::vector<std::string>& a) {
  return scalar_math(e.builtin, e.type.kind == ScalarKind::Int, a);
}

std::string ExprWriter::scalar_math(BuiltinId id, bool is_int, const std::vector<std::string>& a) {
  if (is_int) {
    switch (id) {
      case BuiltinId::Abs: return batch() ? lib("np.abs", "torch.abs", "") + "(" + a[0] + ")" : helper("_wrap", {"abs(" + a[0] + ")"});
      case BuiltinId::Sign:
        return batch() ? lib("np.sign", "torch.sign", "") + "(" + a[0] + ")" : "((" + a[0] + " > 0) - (" + a[0] + " < 0))";
      case BuiltinId::Min: return lib("np.minimum", "torch.minimum", "min") + "(" + join(a) + ")";
      case BuiltinId::Max: return lib("np.maximum", "torch.maximum", "max") + "(" + join(a) + ")";
      case BuiltinId::Clip: {
        std::string mn = lib("np.minimum", "torch.minimum", "min"), mx = lib("np.maximum", "torch.maximum", "max");
        return mn + "(" + mx + "(" + a[0] + ", " + a[1] + "), " + a[2] + ")";
      }
      default: throw std::logic_error("export: no int form of a built-in");
    }
  }
  if (id == BuiltinId::Relu) return helper("_max", {a[0], "0.0"});
  for (const MathName& m : kMath) {
    if (m.id == id) return helper(lib(m.numpy, m.torch, m.python), a);
  }
  throw std::logic_error("export: built-in not written out by the checker");
}

}  // namespace rv::pyexport
