#include "compiler/types/type.h"

#include <charconv>

namespace rv {

std::string to_string(const Type& type) {
  switch (type.kind) {
    case ScalarKind::Int: return "int";
    case ScalarKind::Bool: return "bool";
    case ScalarKind::Float: break;
  }
  if (type.is_vector()) return "float[" + std::to_string(type.length) + "]";
  return "float";
}

std::optional<Type> parse_type(std::string_view text) {
  if (text == "float") return Type::float_();
  if (text == "int") return Type::int_();
  if (text == "bool") return Type::bool_();
  constexpr std::string_view prefix = "float[";
  if (text.size() > prefix.size() + 1 && text.substr(0, prefix.size()) == prefix &&
      text.back() == ']') {
    std::string_view digits = text.substr(prefix.size(), text.size() - prefix.size() - 1);
    uint32_t n = 0;
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (ec == std::errc() && end == digits.data() + digits.size() && n >= 1 &&
        n <= kMaxVectorLength) {
      return Type::vector(n);
    }
  }
  return std::nullopt;
}

}  // namespace rv
