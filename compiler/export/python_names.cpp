#include "compiler/export/python_names.h"

#include <array>
#include <cctype>
#include <string_view>

namespace rv::pyexport {

namespace {

// Python keywords and the names the generated function body calls.
constexpr std::array<std::string_view, 49> kReserved = {
    "False", "None", "True", "and", "as", "assert", "async", "await", "break", "class", "continue",
    "def", "del", "elif", "else", "except", "finally", "for", "from", "global", "if", "import", "in",
    "is", "lambda", "nonlocal", "not", "or", "pass", "raise", "return", "try", "while", "with", "yield",
    "np", "torch", "math", "float", "int", "min", "max", "abs", "round", "len", "range", "zip", "total",
    "batch_size"};

std::string identifier(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') out += c;
    else if (c == '#') out += '_';
  }
  if (out.empty() || std::isdigit(static_cast<unsigned char>(out[0]))) out = "v" + out;
  if (out[0] == '_') out = "v" + out;
  for (std::string_view r : kReserved) {
    if (out == r) return out + "_";
  }
  return out;
}

}  // namespace

std::string NameTable::add(const std::string& name) {
  std::string base = identifier(name), out = base;
  for (int k = 2; taken_.count(out); ++k) out = base + "_" + std::to_string(k);
  taken_.insert(out);
  return out;
}

}  // namespace rv::pyexport
