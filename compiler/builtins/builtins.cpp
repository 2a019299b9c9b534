#include "compiler/builtins/builtins.h"

#include <algorithm>

namespace rv {

namespace {

using S = BuiltinShape;
using B = BuiltinId;

constexpr std::string_view kMath = "math";
constexpr std::string_view kTransform = "transforms";
constexpr std::string_view kCombine = "combining";
constexpr std::string_view kVector = "vectors";
constexpr std::string_view kConvert = "conversions";
constexpr std::string_view kGeometry = "geometry";
constexpr std::string_view kMasks = "masks";
constexpr std::string_view kArrays = "arrays";

// name, id, shape, arity, int_overload, transform, category, signature, doc
constexpr Builtin kBuiltins[] = {
    {"exp", B::Exp, S::Elementwise, 1, false, true, kTransform, "exp(x)", "e to the power x; overflows to inf above about 709.8"},
    {"expm1", B::Expm1, S::Elementwise, 1, false, true, kTransform, "expm1(x)", "exp(x) - 1, accurate near 0"},
    {"sigmoid", B::Sigmoid, S::Elementwise, 1, false, true, kTransform, "sigmoid(x)", "1 / (1 + exp(-x)), in [0, 1]"},
    {"tanh", B::Tanh, S::Elementwise, 1, false, true, kTransform, "tanh(x)", "hyperbolic tangent, in [-1, 1]"},
    {"softplus", B::Softplus, S::Elementwise, 1, false, true, kTransform, "softplus(x)", "log(1 + exp(x)), computed without overflow"},
    {"log", B::Log, S::Elementwise, 1, false, false, kMath, "log(x)", "natural logarithm; log(0) = -inf, log of a negative number is NaN"},
    {"log1p", B::Log1p, S::Elementwise, 1, false, false, kMath, "log1p(x)", "log(1 + x), accurate near 0"},
    {"log2", B::Log2, S::Elementwise, 1, false, false, kMath, "log2(x)", "base-2 logarithm"},
    {"log10", B::Log10, S::Elementwise, 1, false, false, kMath, "log10(x)", "base-10 logarithm"},
    {"sqrt", B::Sqrt, S::Elementwise, 1, false, false, kMath, "sqrt(x)", "square root; NaN for negative x"},
    {"abs", B::Abs, S::Elementwise, 1, true, false, kMath, "abs(x)", "absolute value (int for an int)"},
    {"sign", B::Sign, S::Elementwise, 1, true, false, kMath, "sign(x)", "1 for x > 0, -1 for x < 0, x itself for 0, -0 and NaN"},
    {"relu", B::Relu, S::Elementwise, 1, false, false, kMath, "relu(x)", "max(x, 0); NaN stays NaN"},
    {"floor", B::Floor, S::Elementwise, 1, false, false, kMath, "floor(x)", "largest integral float <= x"},
    {"ceil", B::Ceil, S::Elementwise, 1, false, false, kMath, "ceil(x)", "smallest integral float >= x"},
    {"round", B::Round, S::Elementwise, 1, false, false, kMath, "round(x)", "nearest integral float, halves to even (as numpy.round)"},
    {"sin", B::Sin, S::Elementwise, 1, false, false, kMath, "sin(x)", "sine (radians)"},
    {"cos", B::Cos, S::Elementwise, 1, false, false, kMath, "cos(x)", "cosine (radians)"},
    {"tan", B::Tan, S::Elementwise, 1, false, false, kMath, "tan(x)", "tangent (radians)"},
    {"asin", B::Asin, S::Elementwise, 1, false, false, kMath, "asin(x)", "arcsine; NaN outside [-1, 1]"},
    {"acos", B::Acos, S::Elementwise, 1, false, false, kMath, "acos(x)", "arccosine; NaN outside [-1, 1]"},
    {"atan", B::Atan, S::Elementwise, 1, false, false, kMath, "atan(x)", "arctangent, in (-pi/2, pi/2)"},
    {"sinh", B::Sinh, S::Elementwise, 1, false, false, kMath, "sinh(x)", "hyperbolic sine"},
    {"cosh", B::Cosh, S::Elementwise, 1, false, false, kMath, "cosh(x)", "hyperbolic cosine"},
    {"pow", B::Pow, S::Elementwise, 2, false, false, kMath, "pow(x, y)", "x to the power y, the same as x ** y; NaN for a negative x and a non-integral y"},
    {"atan2", B::Atan2, S::Elementwise, 2, false, false, kMath, "atan2(y, x)", "angle of the point (x, y), in [-pi, pi]"},
    {"hypot", B::Hypot, S::Elementwise, 2, false, false, kMath, "hypot(x, y)", "sqrt(x*x + y*y) without overflow"},
    {"min", B::Min, S::Elementwise, 2, true, false, kCombine, "min(a, b)", "the smaller; NaN if either is NaN (as numpy.minimum)"},
    {"max", B::Max, S::Elementwise, 2, true, false, kCombine, "max(a, b)", "the larger; NaN if either is NaN (as numpy.maximum)"},
    {"clip", B::Clip, S::Elementwise, 3, true, false, kCombine, "clip(x, lo, hi)", "min(max(x, lo), hi): x limited to [lo, hi]; NaN stays NaN"},
    {"sum", B::Sum, S::Reduction, 1, false, false, kVector, "sum(v)", "sum of the elements; of a matrix with `axis=0`, each column's sum, with `axis=1` each row's (as numpy)"},
    {"mean", B::Mean, S::Reduction, 1, false, false, kVector, "mean(v)", "arithmetic mean"},
    {"prod", B::Prod, S::Reduction, 1, false, false, kVector, "prod(v)", "product of the elements"},
    {"std", B::Std, S::Reduction, 1, false, false, kVector, "std(v)", "population standard deviation (divides by N, as numpy.std)"},
    {"var", B::Var, S::Reduction, 1, false, false, kVector, "var(v)", "population variance (divides by N, as numpy.var)"},
    {"norm", B::Norm, S::Reduction, 1, false, false, kVector, "norm(v)", "Euclidean length sqrt(sum(v ** 2)) (as numpy.linalg.norm); `norm(p - t, axis=1)` gives each row's distance"},
    {"min", B::MinOf, S::Reduction, 1, false, false, kVector, "min(v)", "smallest element; NaN if any element is NaN"},
    {"max", B::MaxOf, S::Reduction, 1, false, false, kVector, "max(v)", "largest element; NaN if any element is NaN"},
    {"dot", B::Dot, S::Dot, 2, false, false, kVector, "dot(a, b)", "sum(a * b) of two vectors of the same length"},
    {"len", B::Len, S::Len, 1, false, false, kVector, "len(v)", "number of elements (of rows for a matrix), an int known at compile time"},
    {"normalize", B::Normalize, S::Geometry, 1, false, false, kGeometry, "normalize(v)", "v / max(norm(v), 1e-12): the unit vector along v (a zero vector stays zero, as torch.nn.functional.normalize)"},
    {"cross", B::Cross, S::Geometry, 2, false, false, kGeometry, "cross(a, b)", "the cross product of two float[3]"},
    {"angle_between", B::AngleBetween, S::Geometry, 2, false, false, kGeometry, "angle_between(a, b)", "the angle between two float[N] in [0, pi]: acos(clip(dot(a, b) / (norm(a) * norm(b)), -1, 1)); pi/2 when either is zero"},
    {"quat_conj", B::QuatConj, S::Geometry, 1, false, false, kGeometry, "quat_conj(q)", "the conjugate of a quaternion float[4] (w, x, y, z): (w, -x, -y, -z), the inverse rotation of a unit quaternion"},
    {"quat_mul", B::QuatMul, S::Geometry, 2, false, false, kGeometry, "quat_mul(p, q)", "the Hamilton product of two quaternions (w, x, y, z): the rotation q, then p"},
    {"quat_rotate", B::QuatRotate, S::Geometry, 2, false, false, kGeometry, "quat_rotate(q, v)", "the float[3] v rotated by the unit quaternion q (w, x, y, z), as MuJoCo's mju_rotVecQuat"},
    {"quat_to_matrix", B::QuatToMatrix, S::Geometry, 1, false, false, kGeometry, "quat_to_matrix(q)", "the rotation matrix float[3, 3] of the unit quaternion q (w, x, y, z), as MuJoCo's mju_quat2Mat; `sum(R * v, axis=1)` applies it to v"},
    {"transform", B::Transform, S::Geometry, 2, false, false, kGeometry, "transform(pose, p)", "the point float[3], or each row of the points float[N, 3], moved by the pose float[7] (x, y, z, qw, qx, qy, qz): quat_rotate(q, p) + position"},
    {"any", B::Any, S::Mask, 1, false, false, kMasks, "any(m)", "true when some element of the mask is true"},
    {"all", B::All, S::Mask, 1, false, false, kMasks, "all(m)", "true when every element of the mask is true"},
    {"count", B::Count, S::Mask, 1, false, false, kMasks, "count(m)", "the number of true elements, an int"},
    {"where", B::Where, S::Mask, 3, false, false, kMasks, "where(m, a, b)", "for each element, a where the mask is true and b where it is false (as numpy.where; shapes broadcast)"},
    {"argmin", B::Argmin, S::Array, 1, false, false, kArrays, "argmin(v)", "the index of the smallest element of a float[N], an int; the first one on ties, the first NaN if any (as numpy.argmin)"},
    {"argmax", B::Argmax, S::Array, 1, false, false, kArrays, "argmax(v)", "the index of the largest element of a float[N], an int; the first one on ties, the first NaN if any (as numpy.argmax)"},
    {"with_element", B::WithElement, S::Array, 3, false, false, kArrays, "with_element(v, i, x)", "a copy of the float[N] v with element i (a constant) replaced by x"},
    {"reshape", B::Reshape, S::Array, 3, false, false, kArrays, "reshape(v, n, m)", "the N*M elements of v as a float[n, m], row after row (n and m constants)"},
    {"flatten", B::Flatten, S::Array, 1, false, false, kArrays, "flatten(m)", "the elements of a float[N, M] as a float[N*M], row after row"},
    {"float", B::ToFloat, S::Convert, 1, false, false, kConvert, "float(x)", "x as a float; true is 1.0 and false is 0.0; a mask bool[N] as a float[N] of 1.0 and 0.0"},
    {"int", B::ToInt, S::Convert, 1, false, false, kConvert, "int(x)", "x truncated toward zero; saturates at the int range, NaN becomes 0"},
};

}  // namespace

std::span<const Builtin> all_builtins() { return kBuiltins; }

std::vector<const Builtin*> find_builtins(std::string_view name) {
  std::vector<const Builtin*> out;
  for (const Builtin& b : kBuiltins) {
    if (b.name == name) out.push_back(&b);
  }
  return out;
}

std::vector<std::string> builtin_names() {
  std::vector<std::string> out;
  for (const Builtin& b : kBuiltins) {
    if (std::find(out.begin(), out.end(), b.name) == out.end()) out.emplace_back(b.name);
  }
  return out;
}

namespace {

constexpr std::string_view kCategories[] = {kTransform, kMath, kCombine, kVector, kArrays, kMasks, kGeometry, kConvert};

std::string_view category_note(std::string_view category) {
  if (category == kVector) {
    return "take float[N] and give a scalar; of a matrix float[N, M] without `axis=`, all its elements; "
           "`axis=0` reduces down each column to a float[M], `axis=1` along each row to a float[N]";
  }
  if (category == kMasks) {
    return "comparisons of vectors and matrices give masks bool[N] or bool[N, M], element by element; "
           "`and`, `or` and `not` combine masks, `m[i]` is a bool";
  }
  if (category == kArrays) return "take vectors or matrices; indices and shapes are constants";
  if (category == kConvert) return "take a scalar";
  if (category == kGeometry) return "take vectors of the lengths given; quaternions are float[4] in (w, x, y, z) order, MuJoCo's";
  return "apply elementwise: to an int or float, or to each element of a float[N] "
         "(scalar arguments broadcast)";
}

}  // namespace

std::string builtins_markdown() {
  std::string out;
  for (std::string_view category : kCategories) {
    out += "**" + std::string(category) + "** (" + std::string(category_note(category)) + ")\n\n";
    out += "| call | meaning |\n|---|---|\n";
    for (const Builtin& b : kBuiltins) {
      if (b.category != category) continue;
      out += "| `" + std::string(b.signature) + "` | " + std::string(b.doc) + " |\n";
    }
    out += "\n";
  }
  return out;
}

std::string builtins_reference_card() {
  std::string out;
  for (std::string_view category : kCategories) {
    out += std::string(category) + " (" + std::string(category_note(category)) + "):\n";
    for (const Builtin& b : kBuiltins) {
      if (b.category != category) continue;
      out += "  " + std::string(b.signature) + ": " + std::string(b.doc) + "\n";
    }
  }
  return out;
}

}  // namespace rv
