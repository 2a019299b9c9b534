// The table of built-in functions. One table defines every built-in (name,
// arity, how argument types map to a result type, a one-line meaning with its
// edge cases); the checker types calls from it, `revolvec builtins` and
// docs/language.md print it, and the LLM's reference card is rendered from
// it, so none of them can disagree about what exists.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rv {

enum class BuiltinId : uint8_t {
  // elementwise, one argument
  Exp, Expm1, Log, Log1p, Log2, Log10, Sqrt, Abs, Sign, Tanh, Sigmoid, Softplus, Relu,
  Sin, Cos, Tan, Asin, Acos, Atan, Sinh, Cosh, Floor, Ceil, Round,
  // elementwise, several arguments
  Pow, Atan2, Hypot, Min, Max, Clip,
  // vector to scalar
  Sum, Mean, Prod, Std, Var, Norm, MinOf, MaxOf, Dot, Len,
  // conversions
  ToFloat, ToInt,
  // geometry (lowered by the checker to the operations above)
  Normalize, Cross, QuatConj, QuatMul, QuatRotate, QuatToMatrix, Transform, AngleBetween,
  // masks and arrays (lowered by the checker too)
  Any, All, Count, Where, Argmin, Argmax, WithElement, Reshape, Flatten,
};

enum class BuiltinShape : uint8_t {
  Elementwise,  // numeric scalars or float[N]; scalars broadcast; float[N] if any arg is
  Reduction,    // float[N] -> float; float[N, M] -> float, or a vector with `axis=`
  Dot,          // float[N], float[N] -> float
  Len,          // float[N] -> int, a compile-time constant
  Convert,      // scalar -> float or int
  Geometry,     // vectors of stated lengths; the checker writes them out in the operations above
  Mask,         // any, all, count of a mask; where(mask, a, b) (written out by the checker)
  Array,        // argmin, argmax, with_element, reshape, flatten (written out by the checker)
};

struct Builtin {
  std::string_view name;
  BuiltinId id;
  BuiltinShape shape;
  uint8_t arity;
  bool int_overload;  // Elementwise on all-int scalar arguments gives int (abs, min, ...)
  bool transform;     // a squashing or exponential transform (temperature lint RV3001)
  std::string_view category;   // grouping for the docs and the reference card
  std::string_view signature;  // e.g. "clip(x, lo, hi)"
  std::string_view doc;        // meaning, including NaN/inf and domain edge cases
};

std::span<const Builtin> all_builtins();

// Every overload with this name (min and max have a reduction and a binary form).
std::vector<const Builtin*> find_builtins(std::string_view name);

// Distinct built-in names, in table order (for suggestions).
std::vector<std::string> builtin_names();

// The table as Markdown (docs/language.md embeds it verbatim; a test compares).
std::string builtins_markdown();

// A compact plain-text card for the LLM's system prompt.
std::string builtins_reference_card();

}  // namespace rv
