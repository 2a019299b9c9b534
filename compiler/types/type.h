// The language's value types: float (IEEE f64), int (i64), bool, fixed-length
// float vectors float[N], fixed-shape matrices float[N, M] and boolean masks
// bool[N] / bool[N, M]. Shared by schemas (what environments declare), the
// checker (what expressions have) and the code generators.
//
// The engines see only scalars and flat float vectors: a matrix is its N*M
// elements row after row, and a mask is a float vector holding 0.0 and 1.0.
// `rows` and `mask` exist for the checker, which writes every matrix and mask
// operation out in flat-vector operations, so an engine never needs to know
// either (and `kind` of a vector type is always Float).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rv {

enum class ScalarKind : uint8_t { Float, Int, Bool };

struct Type {
  ScalarKind kind = ScalarKind::Float;
  uint32_t length = 0;  // 0: a scalar; N > 0: a vector of N elements (N*M for a matrix)
  uint32_t rows = 0;    // 0: not a matrix; N: a matrix of N rows of length / N
  bool mask = false;    // a vector of truth values, stored as 0.0 and 1.0

  static Type float_() { return {ScalarKind::Float, 0}; }
  static Type int_() { return {ScalarKind::Int, 0}; }
  static Type bool_() { return {ScalarKind::Bool, 0}; }
  static Type vector(uint32_t n) { return {ScalarKind::Float, n}; }
  static Type matrix(uint32_t rows, uint32_t cols) { return {ScalarKind::Float, rows * cols, rows}; }
  // The same shape holding truth values (mask) or numbers (not).
  Type as_mask(bool m = true) const { Type t = *this; t.mask = m; return t; }

  bool is_vector() const { return length > 0; }  // float[N], float[N, M] or a mask
  bool is_scalar() const { return length == 0; }
  bool is_matrix() const { return rows > 0; }
  bool is_mask() const { return mask; }
  uint32_t cols() const { return rows ? length / rows : length; }
  bool is_numeric() const { return kind != ScalarKind::Bool && !mask; }
  bool is_bool() const { return kind == ScalarKind::Bool && length == 0; }
  // Number of f64 slots the value occupies in an environment's variable array.
  uint32_t width() const { return length == 0 ? 1 : length; }

  friend bool operator==(const Type&, const Type&) = default;
};

// Largest number of elements a type may declare (bounds the cost of a program).
inline constexpr uint32_t kMaxVectorLength = 65536;

std::string to_string(const Type& type);

// Parses "float", "int", "bool", "float[N]" and "float[N, M]" (N*M elements
// in 1..kMaxVectorLength). Masks are not declared, only computed.
std::optional<Type> parse_type(std::string_view text);

}  // namespace rv
