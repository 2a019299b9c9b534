#include "compiler/types/type.h"

#include <charconv>

namespace rv {

std::string to_string(const Type& type) {
  switch (type.kind) {
    case ScalarKind::Int: return "int";
    case ScalarKind::Bool: return "bool";
    case ScalarKind::Float: break;
  }
  if (!type.is_vector()) return "float";
  std::string base = type.mask ? "bool[" : "float[";
  if (type.is_matrix()) {
    return base + std::to_string(type.rows) + ", " + std::to_string(type.cols()) + "]";
  }
  return base + std::to_string(type.length) + "]";
}

namespace {

std::optional<uint32_t> dimension(std::string_view text) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  uint32_t n = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (ec != std::errc() || end != text.data() + text.size() || n < 1 || n > kMaxVectorLength) {
    return std::nullopt;
  }
  return n;
}

}  // namespace

std::optional<Type> parse_type(std::string_view text) {
  if (text == "float") return Type::float_();
  if (text == "int") return Type::int_();
  if (text == "bool") return Type::bool_();
  constexpr std::string_view prefix = "float[";
  if (text.size() <= prefix.size() + 1 || text.substr(0, prefix.size()) != prefix || text.back() != ']') {
    return std::nullopt;
  }
  std::string_view inside = text.substr(prefix.size(), text.size() - prefix.size() - 1);
  std::size_t comma = inside.find(',');
  if (comma == std::string_view::npos) {
    std::optional<uint32_t> n = dimension(inside);
    if (n) return Type::vector(*n);
    return std::nullopt;
  }
  std::optional<uint32_t> rows = dimension(inside.substr(0, comma));
  std::optional<uint32_t> cols = dimension(inside.substr(comma + 1));
  if (!rows || !cols || uint64_t{*rows} * *cols > kMaxVectorLength) return std::nullopt;
  return Type::matrix(*rows, *cols);
}

}  // namespace rv
