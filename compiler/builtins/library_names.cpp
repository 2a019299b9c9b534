#include "compiler/builtins/library_names.h"

#include <array>

namespace rv {

namespace {

constexpr LibraryName kNames[] = {
    // the same computation under another name
    {"clamp", "clip", ""},
    {"maximum", "max", ""},
    {"minimum", "min", ""},
    {"fmax", "max", ""},
    {"fmin", "min", ""},
    {"absolute", "abs", ""},
    {"fabs", "abs", ""},
    {"arctan2", "atan2", ""},
    {"arccos", "acos", ""},
    {"arcsin", "asin", ""},
    {"arctan", "atan", ""},
    {"power", "pow", ""},
    {"amax", "max", ""},
    {"amin", "min", ""},
    {"float32", "float", ""},
    {"float64", "float", ""},
    // the same meaning, written differently
    {"square", "", "write `x ** 2`"},
    {"normalize", "normalize", ""},  // torch.nn.functional.normalize's defaults: p = 2, eps = 1e-12
    {"cosine_similarity", "", "write `dot(a, b) / (norm(a) * norm(b))`"},
    {"mse_loss", "", "write `mean((a - b) ** 2)`"},
    {"l1_loss", "", "write `mean(abs(a - b))`"},
    {"where", "where", ""},
    {"select", "", "use a conditional: `if c then a else b`"},
    {"logical_and", "", "write `a and b` (elementwise for masks)"},
    {"logical_or", "", "write `a or b` (elementwise for masks)"},
    {"logical_not", "", "write `not a` (elementwise for masks)"},
    {"isnan", "", "a value is NaN when `x != x`"},
    {"exp2", "", "write `pow(2.0, x)`"},
    {"cdist", "", "the distance between two points is `norm(a - b)`; for several, one `norm` per pair"},
    {"dist", "", "the distance between two points is `norm(a - b)`"},
    {"pairwise_distance", "", "the distance between two points is `norm(a - b)`"},
    {"diff", "", "differences of neighbours are shifted slices: `v[1:4] - v[0:3]` for a float[4]"},
    {"array", "", "vectors are written `[a, b, c]`; inputs already have their declared types"},
    {"asarray", "", "vectors are written `[a, b, c]`; inputs already have their declared types"},
    {"tensor", "", "vectors are written `[a, b, c]`; inputs already have their declared types"},
    {"zeros", "", "a scalar broadcasts: write `0.0` where a vector of zeros would go"},
    {"zeros_like", "", "a scalar broadcasts: write `0.0` where a vector of zeros would go"},
    {"ones_like", "", "a scalar broadcasts: write `1.0` where a vector of ones would go"},
    {"average", "", "write `mean(v)`"},
    {"pi", "", "write the number: `3.141592653589793`"},
    {"e", "", "write `exp(1.0)`"},
    {"inf", "", "there is no infinity literal; a large bound such as `1e9` usually serves"},
    // nothing to call
    {"rand", "", "none: a reward is a deterministic function of the state, so there are no random numbers"},
    {"randn", "", "none: a reward is a deterministic function of the state, so there are no random numbers"},
    {"random", "", "none: a reward is a deterministic function of the state, so there are no random numbers"},
    {"uniform", "", "none: a reward is a deterministic function of the state, so there are no random numbers"},
    {"normal", "", "none: a reward is a deterministic function of the state, so there are no random numbers"},
    {"percentile", "", "none: there are no order statistics; `min`, `max` and `mean` of a vector exist"},
    {"quantile", "", "none: there are no order statistics; `min`, `max` and `mean` of a vector exist"},
    {"median", "", "none: there are no order statistics; `min`, `max` and `mean` of a vector exist"},
    {"sort", "", "none: there is no sorting; `min` and `max` of a vector exist"},
    {"argmax", "argmax", ""},
    {"argmin", "argmin", ""},
    {"cumsum", "", "none: there are no running sums; write the partial sums with slices, as `sum(v[0:3])`"},
    {"cross", "cross", ""},
    {"concatenate", "", "none: write the elements in a vector literal, `[a[0], a[1], b[0]]`"},
    {"cat", "", "none: write the elements in a vector literal, `[a[0], a[1], b[0]]`"},
    {"stack", "", "none: write the elements in a vector literal, `[a[0], a[1], b[0]]`"},
    {"softmax", "", "none: there is no softmax over a vector; `exp(x) / sum(exp(x))` computes it"},
    {"count_nonzero", "", "for a mask write `count(m)`, as `count(v > 0.0)`; for numbers `count(v != 0.0)`"},
    {"any", "any", ""},
    {"all", "all", ""},
    {"reshape", "reshape", ""},
    {"flatten", "flatten", ""},
    {"ravel", "flatten", ""},
    {"logical_xor", "", "write `a != b` for bools; for masks, `(a or b) and not (a and b)`"},
    {"matmul", "", "a matrix times a vector is `sum(m * v, axis=1)`: `v` multiplies each row"},
    {"einsum", "", "write the sum out: `sum(a * b, axis=1)` gives the dot product of each row of `a` with `b`"},
    {"quat_apply", "quat_rotate", ""},
    {"quat_rotate", "quat_rotate", ""},
    {"quat_mul", "quat_mul", ""},
    {"quat_conjugate", "quat_conj", ""},
    {"quaternion_to_matrix", "quat_to_matrix", ""},
};

constexpr std::array<std::string_view, 9> kModules = {"np", "numpy", "torch", "math", "F", "jnp", "jax", "scipy", "th"};

}  // namespace

bool is_library_module(std::string_view first_part) {
  for (std::string_view m : kModules) {
    if (m == first_part) return true;
  }
  return false;
}

const LibraryName* find_library_name(std::string_view callee) {
  std::size_t dot = callee.rfind('.');
  std::string_view last = dot == std::string_view::npos ? callee : callee.substr(dot + 1);
  for (const LibraryName& n : kNames) {
    if (n.name == last) return &n;
  }
  return nullptr;
}

}  // namespace rv
