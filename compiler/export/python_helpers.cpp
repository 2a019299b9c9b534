#include "compiler/export/python_helpers.h"

#include <stdexcept>
#include <string_view>
#include <vector>

namespace rv::pyexport {

namespace {

struct Helper {
  std::string_view name;
  std::vector<std::string_view> calls;  // helpers its text uses
  std::string_view numpy, torch, python;  // empty: not used by that flavour
};

// Float operations the libraries compute differently.
const std::vector<Helper>& float_helpers() {
  static const std::vector<Helper> table = {
      {"_min", {},
       "def _min(a, b):  # NaN wins, the first operand wins ties\n"
       "    return np.where((a <= b) | (a != a), a, b)\n",
       "def _min(a, b):  # NaN wins, the first operand wins ties\n"
       "    a, b = torch.as_tensor(a, dtype=torch.float64), torch.as_tensor(b, dtype=torch.float64)\n"
       "    return torch.where((a <= b) | torch.isnan(a), a, b)\n",
       "def _min(a, b):  # NaN wins, the first operand wins ties\n"
       "    return a if (a <= b or a != a) else b\n"},
      {"_max", {},
       "def _max(a, b):  # NaN wins, the first operand wins ties\n"
       "    return np.where((a >= b) | (a != a), a, b)\n",
       "def _max(a, b):  # NaN wins, the first operand wins ties\n"
       "    a, b = torch.as_tensor(a, dtype=torch.float64), torch.as_tensor(b, dtype=torch.float64)\n"
       "    return torch.where((a >= b) | torch.isnan(a), a, b)\n",
       "def _max(a, b):  # NaN wins, the first operand wins ties\n"
       "    return a if (a >= b or a != a) else b\n"},
      {"_clip", {"_min", "_max"},
       "def _clip(x, lo, hi):\n    return _min(_max(x, lo), hi)\n",
       "def _clip(x, lo, hi):\n    return _min(_max(x, lo), hi)\n",
       "def _clip(x, lo, hi):\n    return _min(_max(x, lo), hi)\n"},
      {"_sign", {},
       "def _sign(x):  # 0, -0 and NaN give themselves\n"
       "    return np.where(x > 0, 1.0, np.where(x < 0, -1.0, x))\n",
       "def _sign(x):  # 0, -0 and NaN give themselves\n"
       "    x = torch.as_tensor(x, dtype=torch.float64)\n"
       "    one = torch.ones_like(x)\n"
       "    return torch.where(x > 0, one, torch.where(x < 0, -one, x))\n",
       "def _sign(x):  # 0, -0 and NaN give themselves\n"
       "    return 1.0 if x > 0 else (-1.0 if x < 0 else x)\n"},
      {"_sq", {}, "def _sq(x):\n    return x * x\n", "def _sq(x):\n    return x * x\n",
       "def _sq(x):\n    return x * x\n"},
      {"_sigmoid", {},
       "def _sigmoid(x):\n    return 1.0 / (1.0 + np.exp(-x))\n",
       "def _sigmoid(x):\n    return 1.0 / (1.0 + torch.exp(-torch.as_tensor(x, dtype=torch.float64)))\n",
       ""},
      {"_softplus", {"_max", "_log1p"},
       "def _softplus(x):  # max(x, 0) + log1p(exp(-|x|)), never overflows\n"
       "    return _max(x, 0.0) + np.log1p(np.exp(-np.abs(x)))\n",
       "def _softplus(x):  # max(x, 0) + log1p(exp(-|x|)), never overflows\n"
       "    x = torch.as_tensor(x, dtype=torch.float64)\n"
       "    return _max(x, 0.0) + _log1p(torch.exp(-torch.abs(x)))\n",
       "def _softplus(x):  # max(x, 0) + log1p(exp(-|x|)), never overflows\n"
       "    return _max(x, 0.0) + math.log1p(math.exp(-abs(x)))\n"},
      {"_mod", {"_fmod"},
       "def _mod(a, b):  # Python's float %: the sign of b, NaN for b == 0\n"
       "    r = np.fmod(a, b)\n"
       "    zero = r == 0\n"
       "    r = np.where(~zero & ((r < 0) != (b < 0)), r + b, r)\n"
       "    return np.where(zero, np.copysign(0.0, b), r)\n",
       "def _mod(a, b):  # Python's float %: the sign of b, NaN for b == 0\n"
       "    a, b = torch.broadcast_tensors(torch.as_tensor(a, dtype=torch.float64), torch.as_tensor(b, dtype=torch.float64))\n"
       "    r = torch.fmod(a, b)\n"
       "    # torch.fmod is not exact for a subnormal b or a huge a / b: those elements through math.fmod\n"
       "    slow = (torch.abs(b) < 2.2250738585072014e-308) | (torch.abs(a / b) >= 4503599627370496.0)\n"
       "    if bool(slow.any()):\n"
       "        exact = [_fmod(x, y) for x, y in zip(a[slow].tolist(), b[slow].tolist())]\n"
       "        r = r.clone()\n"
       "        r[slow] = torch.tensor(exact, dtype=torch.float64, device=r.device)\n"
       "    zero = r == 0\n"
       "    r = torch.where(~zero & ((r < 0) != (b < 0)), r + b, r)\n"
       "    return torch.where(zero, torch.copysign(torch.zeros_like(r), b), r)\n",
       "def _mod(a, b):  # Python's float %, but NaN for b == 0 or infinite a\n"
       "    try:\n        r = math.fmod(a, b)\n    except ValueError:\n        return math.nan\n"
       "    if r == 0.0:\n        return math.copysign(0.0, b)\n"
       "    return r + b if (r < 0.0) != (b < 0.0) else r\n"},
      {"_fmod", {}, "",
       "def _fmod(x, y):  # C's fmod of two floats, NaN where math.fmod raises\n"
       "    try:\n        return math.fmod(x, y)\n    except ValueError:\n        return math.nan\n",
       ""},
  };
  return table;
}

// Conversions and int64 arithmetic.
const std::vector<Helper>& int_helpers() {
  static const std::vector<Helper> table = {
      {"_to_int", {},
       "def _to_int(x):  # truncate toward zero, saturate at the int64 range, NaN gives 0\n"
       "    x = np.asarray(x, dtype=np.float64)\n"
       "    t = np.clip(np.where(np.isnan(x), 0.0, x), -9223372036854775808.0, 9223372036854774784.0)\n"
       "    return np.where(x >= 9223372036854775808.0, np.int64(9223372036854775807), t.astype(np.int64))\n",
       "def _to_int(x):  # truncate toward zero, saturate at the int64 range, NaN gives 0\n"
       "    x = torch.as_tensor(x, dtype=torch.float64)\n"
       "    t = torch.where(torch.isnan(x), torch.zeros_like(x), x)\n"
       "    t = t.clamp(-9223372036854775808.0, 9223372036854774784.0).to(torch.int64)\n"
       "    return torch.where(x >= 9223372036854775808.0, torch.full_like(t, 9223372036854775807), t)\n",
       "def _to_int(x):  # truncate toward zero, saturate at the int64 range, NaN gives 0\n"
       "    if x != x:\n        return 0\n"
       "    if x >= 9223372036854775808.0:\n        return 9223372036854775807\n"
       "    if x <= -9223372036854775808.0:\n        return -9223372036854775808\n"
       "    return int(x)\n"},
      {"_int_input", {"_to_int", "_wrap"},
       "def _int_input(x):  # integers as they are, floats as int(x) does\n"
       "    x = np.asarray(x)\n"
       "    return x.astype(np.int64) if np.issubdtype(x.dtype, np.integer) else _to_int(x)\n",
       "def _int_input(x):  # integers as they are, floats as int(x) does\n"
       "    x = torch.as_tensor(x)\n"
       "    return _to_int(x) if x.is_floating_point() else x.to(torch.int64)\n",
       "def _int_input(x):  # integers as they are, floats as int(x) does\n"
       "    return _wrap(x) if isinstance(x, int) else _to_int(float(x))\n"},
      {"_wrap", {}, "", "",
       "def _wrap(x):  # int64 wrap-around\n"
       "    return (x + 9223372036854775808) % 18446744073709551616 - 9223372036854775808\n"},
      {"_ifloordiv", {"_wrap"},
       "def _ifloordiv(a, b):  # floor division; by zero gives 0, INT64_MIN // -1 wraps\n"
       "    bad = (b == 0) | ((a == -9223372036854775808) & (b == -1))\n"
       "    return np.where(b == 0, 0, a // np.where(bad, 1, b))\n",
       "def _ifloordiv(a, b):  # floor division; by zero gives 0, INT64_MIN // -1 wraps\n"
       "    a, b = torch.as_tensor(a, dtype=torch.int64), torch.as_tensor(b, dtype=torch.int64)\n"
       "    bad = (b == 0) | ((a == -9223372036854775808) & (b == -1))\n"
       "    q = torch.div(a, torch.where(bad, torch.ones_like(b), b), rounding_mode=\"floor\")\n"
       "    return torch.where(b == 0, torch.zeros_like(q), q)\n",
       "def _ifloordiv(a, b):  # floor division; by zero gives 0, INT64_MIN // -1 wraps\n"
       "    return 0 if b == 0 else _wrap(a // b)\n"},
      {"_imod", {},
       "def _imod(a, b):  # remainder with the sign of b; by zero gives 0\n"
       "    bad = (b == 0) | ((a == -9223372036854775808) & (b == -1))\n"
       "    return a % np.where(bad, 1, b)\n",
       "def _imod(a, b):  # remainder with the sign of b; by zero gives 0\n"
       "    a, b = torch.as_tensor(a, dtype=torch.int64), torch.as_tensor(b, dtype=torch.int64)\n"
       "    bad = (b == 0) | ((a == -9223372036854775808) & (b == -1))\n"
       "    return torch.remainder(a, torch.where(bad, torch.ones_like(b), b))\n",
       "def _imod(a, b):  # remainder with the sign of b; by zero gives 0\n"
       "    return 0 if b == 0 else a % b\n"},
  };
  return table;
}

// Reductions, strictly left to right like the engines (numpy's pairwise
// sum would round differently).
const std::vector<Helper>& reduction_helpers() {
  static const std::vector<Helper> table = {
      {"_sum", {},
       "def _sum(v):\n    acc = v[:, 0]\n    for i in range(1, v.shape[1]):\n        acc = acc + v[:, i]\n    return acc\n",
       "def _sum(v):\n    acc = v[:, 0]\n    for i in range(1, v.shape[1]):\n        acc = acc + v[:, i]\n    return acc\n",
       "def _sum(v):\n    acc = v[0]\n    for x in v[1:]:\n        acc = acc + x\n    return acc\n"},
      {"_prod", {},
       "def _prod(v):\n    acc = v[:, 0]\n    for i in range(1, v.shape[1]):\n        acc = acc * v[:, i]\n    return acc\n",
       "def _prod(v):\n    acc = v[:, 0]\n    for i in range(1, v.shape[1]):\n        acc = acc * v[:, i]\n    return acc\n",
       "def _prod(v):\n    acc = v[0]\n    for x in v[1:]:\n        acc = acc * x\n    return acc\n"},
      {"_mean", {"_sum"},
       "def _mean(v):\n    return _sum(v) / v.shape[1]\n",
       "def _mean(v):\n    return _sum(v) / v.shape[1]\n",
       "def _mean(v):\n    return _sum(v) / len(v)\n"},
      {"_var", {"_mean"},
       "def _var(v):  # population variance, two passes\n    m = _mean(v)\n    acc = (v[:, 0] - m) * (v[:, 0] - m)\n"
       "    for i in range(1, v.shape[1]):\n        d = v[:, i] - m\n        acc = acc + d * d\n    return acc / v.shape[1]\n",
       "def _var(v):  # population variance, two passes\n    m = _mean(v)\n    acc = (v[:, 0] - m) * (v[:, 0] - m)\n"
       "    for i in range(1, v.shape[1]):\n        d = v[:, i] - m\n        acc = acc + d * d\n    return acc / v.shape[1]\n",
       "def _var(v):  # population variance, two passes\n    m = _mean(v)\n    acc = (v[0] - m) * (v[0] - m)\n"
       "    for x in v[1:]:\n        acc = acc + (x - m) * (x - m)\n    return acc / len(v)\n"},
      {"_std", {"_var"},
       "def _std(v):\n    return np.sqrt(_var(v))\n",
       "def _std(v):\n    return torch.sqrt(_var(v))\n",
       "def _std(v):\n    return math.sqrt(_var(v))\n"},
      {"_dot", {},
       "def _dot(a, b):\n    acc = a[:, 0] * b[:, 0]\n    for i in range(1, a.shape[1]):\n        acc = acc + a[:, i] * b[:, i]\n    return acc\n",
       "def _dot(a, b):\n    acc = a[:, 0] * b[:, 0]\n    for i in range(1, a.shape[1]):\n        acc = acc + a[:, i] * b[:, i]\n    return acc\n",
       "def _dot(a, b):\n    acc = a[0] * b[0]\n    for x, y in zip(a[1:], b[1:]):\n        acc = acc + x * y\n    return acc\n"},
      {"_norm", {"_dot"},
       "def _norm(v):\n    return np.sqrt(_dot(v, v))\n",
       "def _norm(v):\n    return torch.sqrt(_dot(v, v))\n",
       "def _norm(v):\n    return math.sqrt(_dot(v, v))\n"},
      {"_min_of", {"_min"},
       "def _min_of(v):\n    acc = v[:, 0]\n    for i in range(1, v.shape[1]):\n        acc = _min(acc, v[:, i])\n    return acc\n",
       "def _min_of(v):\n    acc = v[:, 0]\n    for i in range(1, v.shape[1]):\n        acc = _min(acc, v[:, i])\n    return acc\n",
       "def _min_of(v):\n    acc = v[0]\n    for x in v[1:]:\n        acc = _min(acc, x)\n    return acc\n"},
      {"_max_of", {"_max"},
       "def _max_of(v):\n    acc = v[:, 0]\n    for i in range(1, v.shape[1]):\n        acc = _max(acc, v[:, i])\n    return acc\n",
       "def _max_of(v):\n    acc = v[:, 0]\n    for i in range(1, v.shape[1]):\n        acc = _max(acc, v[:, i])\n    return acc\n",
       "def _max_of(v):\n    acc = v[0]\n    for x in v[1:]:\n        acc = _max(acc, x)\n    return acc\n"},
      {"_vec", {},
       "def _vec(n, *xs):  # a (n, len(xs)) array from scalars or (n,) arrays\n"
       "    return np.stack([np.broadcast_to(np.asarray(x, dtype=np.float64), (n,)) for x in xs], axis=1)\n",
       "def _vec(n, *xs):  # a (n, len(xs)) tensor from scalars or (n,) tensors\n"
       "    return torch.stack([torch.as_tensor(x, dtype=torch.float64).expand(n) for x in xs], dim=1)\n",
       ""},
      {"_rep", {},
       "def _rep(x, k, n):  # a scalar or (n,) array repeated as k columns\n"
       "    return np.repeat(np.broadcast_to(np.asarray(x, dtype=np.float64), (n,))[:, None], k, axis=1)\n",
       "def _rep(x, k, n):  # a scalar or (n,) tensor repeated as k columns\n"
       "    return torch.as_tensor(x, dtype=torch.float64).expand(n).unsqueeze(1).expand(n, k)\n",
       ""},
      {"_out", {},
       "def _out(x, n):\n    return np.broadcast_to(np.asarray(x, dtype=np.float64), (n,)).copy()\n",
       "def _out(x, n):\n    return torch.as_tensor(x, dtype=torch.float64).expand(n).clone()\n",
       ""},
  };
  return table;
}

// Plain Python only: IEEE results where `/`, `math` and `round` raise.
const std::vector<Helper>& python_math_helpers() {
  auto guarded = [](const char* name, const char* call, const char* error, const char* result) {
    return std::string("def ") + name + "(x):\n    try:\n        return " + call + "(x)\n    except " + error +
           ":\n        return " + result + "\n";
  };
  static const std::vector<std::string> texts = {
      guarded("_exp", "math.exp", "OverflowError", "math.inf"),
      guarded("_expm1", "math.expm1", "OverflowError", "math.inf"),
      guarded("_sinh", "math.sinh", "OverflowError", "math.copysign(math.inf, x)"),
      guarded("_cosh", "math.cosh", "OverflowError", "math.inf"),
      guarded("_log", "math.log", "ValueError", "-math.inf if x == 0 else math.nan"),
      guarded("_log2", "math.log2", "ValueError", "-math.inf if x == 0 else math.nan"),
      guarded("_log10", "math.log10", "ValueError", "-math.inf if x == 0 else math.nan"),
      guarded("_log1p", "math.log1p", "ValueError", "-math.inf if x == -1 else math.nan"),
      guarded("_sqrt", "math.sqrt", "ValueError", "math.nan"),
      guarded("_sin", "math.sin", "ValueError", "math.nan"),
      guarded("_cos", "math.cos", "ValueError", "math.nan"),
      guarded("_tan", "math.tan", "ValueError", "math.nan"),
      guarded("_asin", "math.asin", "ValueError", "math.nan"),
      guarded("_acos", "math.acos", "ValueError", "math.nan"),
  };
  static const std::vector<Helper> table = [] {
    std::vector<Helper> t;
    for (const std::string& text : texts) {
      std::string_view name(text.data() + 4, text.find('(') - 4);
      t.push_back({name, {}, "", "", text});
    }
    t.push_back({"_sigmoid", {"_exp"}, "", "", "def _sigmoid(x):\n    return 1.0 / (1.0 + _exp(-x))\n"});
    t.push_back({"_div", {}, "", "",
                 "def _div(a, b):  # IEEE division: inf or NaN for b == 0\n"
                 "    try:\n        return a / b\n    except ZeroDivisionError:\n"
                 "        if a != a or a == 0.0:\n            return math.nan\n"
                 "        return math.copysign(math.inf, a) * math.copysign(1.0, b)\n"});
    t.push_back({"_pow", {}, "", "",
                 "def _pow(a, b):  # C's pow: inf on overflow and for 0 ** -y, NaN for a < 0 ** non-integer\n"
                 "    try:\n        return math.pow(a, b)\n    except (OverflowError, ValueError):\n"
                 "        integral = b == math.floor(b)\n"
                 "        if a < 0.0 and not integral:\n            return math.nan\n"
                 "        odd = integral and math.fmod(b, 2.0) != 0.0\n"
                 "        return math.copysign(math.inf, a) if odd else math.inf\n"});
    t.push_back({"_floor", {}, "", "",
                 "def _floor(x):  # a float, keeping the sign of zero\n"
                 "    return x if not math.isfinite(x) else math.copysign(float(math.floor(x)), x)\n"});
    t.push_back({"_ceil", {}, "", "",
                 "def _ceil(x):  # a float, keeping the sign of zero\n"
                 "    return x if not math.isfinite(x) else math.copysign(float(math.ceil(x)), x)\n"});
    t.push_back({"_round", {}, "", "",
                 "def _round(x):  # halves to even, a float, keeping the sign of zero\n"
                 "    return x if not math.isfinite(x) else math.copysign(float(round(x)), x)\n"});
    return t;
  }();
  return table;
}

// torch only: where its CPU kernels leave libm's results by more than a
// few ulp (early overflow of sinh and cosh, subnormal inputs flushed to 0).
const std::vector<Helper>& torch_helpers() {
  static const std::vector<Helper> table = {
      {"_sinh", {}, "",
       "def _sinh(x):  # torch.sinh is inf above log(DBL_MAX); libm squares exp(|x| / 2) there\n"
       "    x = torch.as_tensor(x, dtype=torch.float64)\n"
       "    h = torch.exp(torch.abs(x) * 0.5)\n"
       "    return torch.where(torch.abs(x) > 709.782712893384, torch.sign(x) * ((h * 0.5) * h), torch.sinh(x))\n",
       ""},
      {"_cosh", {}, "",
       "def _cosh(x):  # torch.cosh is inf above log(DBL_MAX); libm squares exp(|x| / 2) there\n"
       "    x = torch.as_tensor(x, dtype=torch.float64)\n"
       "    h = torch.exp(torch.abs(x) * 0.5)\n"
       "    return torch.where(torch.abs(x) > 709.782712893384, (h * 0.5) * h, torch.cosh(x))\n",
       ""},
      {"_tan", {}, "",
       "def _tan(x):  # torch.tan flushes subnormal x to 0; tan(x) is x there\n"
       "    x = torch.as_tensor(x, dtype=torch.float64)\n"
       "    return torch.where(torch.abs(x) < 2.2250738585072014e-308, x, torch.tan(x))\n",
       ""},
      {"_log1p", {}, "",
       "def _log1p(x):  # torch.log1p flushes subnormal x to 0 (log1p(x) is x there) and is inf above 1e307\n"
       "    x = torch.as_tensor(x, dtype=torch.float64)\n"
       "    y = torch.where(x > 1e307, torch.log(x), torch.log1p(x))\n"
       "    return torch.where(torch.abs(x) < 2.2250738585072014e-308, x, y)\n",
       ""},
  };
  return table;
}

const Helper* find_helper(std::string_view name, PythonFlavour flavour) {
  for (const auto* table : {&float_helpers(), &int_helpers(), &reduction_helpers(), &torch_helpers(), &python_math_helpers()}) {
    for (const Helper& h : *table) {
      std::string_view text = flavour == PythonFlavour::Numpy ? h.numpy
                              : flavour == PythonFlavour::Torch ? h.torch : h.python;
      if (h.name == name && !text.empty()) return &h;
    }
  }
  return nullptr;
}

// `name` and what it calls; a call listed for another flavour's text only
// is skipped.
void collect(std::string_view name, PythonFlavour flavour, std::set<std::string>& out, bool required = true) {
  const Helper* h = find_helper(name, flavour);
  if (!h && !required) return;
  if (!h) throw std::logic_error("no Python helper " + std::string(name));
  if (!out.insert(std::string(name)).second) return;
  for (std::string_view c : h->calls) collect(c, flavour, out, false);
}

}  // namespace

std::string helper_source(const std::set<std::string>& names, PythonFlavour flavour) {
  std::set<std::string> all;
  for (const std::string& n : names) collect(n, flavour, all);
  std::string out;
  for (const auto* table : {&float_helpers(), &int_helpers(), &reduction_helpers(), &torch_helpers(), &python_math_helpers()}) {
    for (const Helper& h : *table) {
      if (!all.count(std::string(h.name))) continue;
      const Helper* mine = find_helper(h.name, flavour);
      if (mine != &h) continue;
      std::string_view text = flavour == PythonFlavour::Numpy ? h.numpy
                              : flavour == PythonFlavour::Torch ? h.torch : h.python;
      out += "\n\n";
      out += text;
    }
  }
  return out;
}

}  // namespace rv::pyexport
