// The language's value types: float (IEEE f64), int (i64), bool, and
// fixed-length float vectors float[N]. Shared by schemas (what environments
// declare), the checker (what expressions have) and later the code generator.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rv {

enum class ScalarKind : uint8_t { Float, Int, Bool };

struct Type {
  ScalarKind kind = ScalarKind::Float;
  uint32_t length = 0;  // 0: a scalar; N > 0: float[N]

  static Type float_() { return {ScalarKind::Float, 0}; }
  static Type int_() { return {ScalarKind::Int, 0}; }
  static Type bool_() { return {ScalarKind::Bool, 0}; }
  static Type vector(uint32_t n) { return {ScalarKind::Float, n}; }

  bool is_vector() const { return length > 0; }
  bool is_scalar() const { return length == 0; }
  bool is_numeric() const { return kind != ScalarKind::Bool; }  // vectors are float
  bool is_bool() const { return kind == ScalarKind::Bool && length == 0; }
  // Number of f64 slots the value occupies in an environment's variable array.
  uint32_t width() const { return length == 0 ? 1 : length; }

  friend bool operator==(const Type&, const Type&) = default;
};

// Largest vector length a type may declare (bounds the cost of a program).
inline constexpr uint32_t kMaxVectorLength = 65536;

std::string to_string(const Type& type);

// Parses "float", "int", "bool", "float[N]" (N in 1..kMaxVectorLength).
std::optional<Type> parse_type(std::string_view text);

}  // namespace rv
