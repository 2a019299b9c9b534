// The meaning of every operation of the language on one value, written once.
//
// The interpreter calls these functions; the JIT's code generator emits the
// same operations in the same order (runtime/jit/codegen.cpp says, next to
// each case, which function here it mirrors). Both then agree bit for bit on
// every input: IEEE double arithmetic with no contraction or reassociation,
// libm for transcendental functions, and a defined result where C++ or LLVM
// would have undefined behaviour (integer division by zero, overflow,
// float-to-int conversion out of range).
//
// NaN payloads are the one thing not specified: hardware and libm may
// return different NaNs for the same NaN-producing input; tests compare
// "both NaN" rather than bits.
#pragma once

#include <math.h>  // roundeven

#include <cmath>
#include <cstdint>
#include <limits>

#include "compiler/checked/checked.h"

namespace rv::sem {

// ---------------------------------------------------------------- floats

// NaN-propagating min and max (as numpy.minimum / numpy.maximum): the first
// operand wins ties, so min(0.0, -0.0) is 0.0.
inline double min(double a, double b) { return (a <= b || a != a) ? a : b; }
inline double max(double a, double b) { return (a >= b || a != a) ? a : b; }
inline double clip(double x, double lo, double hi) { return min(max(x, lo), hi); }

inline double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : x); }
inline double relu(double x) { return max(x, 0.0); }
inline double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }
// log(1 + exp(x)) without overflow: max(x, 0) + log1p(exp(-|x|)).
inline double softplus(double x) { return max(x, 0.0) + std::log1p(std::exp(-std::fabs(x))); }
inline double round_even(double x) { return ::roundeven(x); }  // glibc, C23

// Python's float `%`: the result has the sign of the divisor (NaN for b == 0).
inline double mod(double a, double b) {
  double r = std::fmod(a, b);
  if (r != 0.0) {
    if ((r < 0.0) != (b < 0.0)) r += b;
  } else {
    r = std::copysign(0.0, b);
  }
  return r;
}
inline double floor_div(double a, double b) { return std::floor(a / b); }

// ---------------------------------------------------------------- ints

inline int64_t wrap_add(int64_t a, int64_t b) {
  return static_cast<int64_t>(static_cast<uint64_t>(a) + static_cast<uint64_t>(b));
}
inline int64_t wrap_sub(int64_t a, int64_t b) {
  return static_cast<int64_t>(static_cast<uint64_t>(a) - static_cast<uint64_t>(b));
}
inline int64_t wrap_mul(int64_t a, int64_t b) {
  return static_cast<int64_t>(static_cast<uint64_t>(a) * static_cast<uint64_t>(b));
}
inline int64_t wrap_neg(int64_t a) { return wrap_sub(0, a); }
inline int64_t abs(int64_t a) { return a < 0 ? wrap_neg(a) : a; }
inline int64_t sign(int64_t a) { return a > 0 ? 1 : (a < 0 ? -1 : 0); }
inline int64_t min(int64_t a, int64_t b) { return a <= b ? a : b; }
inline int64_t max(int64_t a, int64_t b) { return a >= b ? a : b; }
inline int64_t clip(int64_t x, int64_t lo, int64_t hi) { return min(max(x, lo), hi); }

// Floor division and remainder as in Python; division by zero gives 0, and
// INT64_MIN // -1 wraps to INT64_MIN (remainder 0).
inline int64_t floor_div(int64_t a, int64_t b) {
  if (b == 0) return 0;
  if (a == std::numeric_limits<int64_t>::min() && b == -1) return a;
  int64_t q = a / b, r = a % b;
  return (r != 0 && ((r ^ b) < 0)) ? q - 1 : q;
}
inline int64_t mod(int64_t a, int64_t b) {
  if (b == 0 || (a == std::numeric_limits<int64_t>::min() && b == -1)) return 0;
  int64_t r = a % b;
  return (r != 0 && ((r ^ b) < 0)) ? r + b : r;
}

// Truncation toward zero that saturates at the int64 range; NaN gives 0
// (LLVM's llvm.fptosi.sat).
inline int64_t to_int(double x) {
  if (x != x) return 0;
  if (x >= 9223372036854775808.0) return std::numeric_limits<int64_t>::max();
  if (x <= -9223372036854775808.0) return std::numeric_limits<int64_t>::min();
  return static_cast<int64_t>(x);
}

// ---------------------------------------------------------------- vectors

// Reductions run left to right from the first element (no reassociation, so
// the result does not depend on vector width); n >= 1 always.
inline double sum(const double* v, uint32_t n) {
  double acc = v[0];
  for (uint32_t i = 1; i < n; ++i) acc += v[i];
  return acc;
}
inline double prod(const double* v, uint32_t n) {
  double acc = v[0];
  for (uint32_t i = 1; i < n; ++i) acc *= v[i];
  return acc;
}
inline double mean(const double* v, uint32_t n) { return sum(v, n) / static_cast<double>(n); }
// Population variance, two passes: mean first, then the mean squared deviation.
inline double var(const double* v, uint32_t n) {
  double m = mean(v, n);
  double d0 = v[0] - m;
  double acc = d0 * d0;
  for (uint32_t i = 1; i < n; ++i) {
    double d = v[i] - m;
    acc += d * d;
  }
  return acc / static_cast<double>(n);
}
inline double std_dev(const double* v, uint32_t n) { return std::sqrt(var(v, n)); }
inline double dot(const double* a, const double* b, uint32_t n) {
  double acc = a[0] * b[0];
  for (uint32_t i = 1; i < n; ++i) acc += a[i] * b[i];
  return acc;
}
inline double norm(const double* v, uint32_t n) { return std::sqrt(dot(v, v, n)); }
inline double min_of(const double* v, uint32_t n) {
  double acc = v[0];
  for (uint32_t i = 1; i < n; ++i) acc = min(acc, v[i]);
  return acc;
}
inline double max_of(const double* v, uint32_t n) {
  double acc = v[0];
  for (uint32_t i = 1; i < n; ++i) acc = max(acc, v[i]);
  return acc;
}

// `x ** 2` is evaluated as x * x (exact, as numpy does for a power of two);
// every other power calls libm's pow.
bool exponent_is_two(const checked::Expr& exponent);

}  // namespace rv::sem
