// Hostile input: every input gets diagnostics, never a crash, a hang or a
// stack overflow. Deep nesting in every form, very long chains, huge
// programs, and a fixed-seed stream of random bytes and token soups (the
// libFuzzer target in fuzz/ does this without end).
#include <doctest/doctest.h>


#include "compiler/support/random.h"
#include "tests/unit/test_support.h"

namespace rv::test {
namespace {

std::string wrap(const std::string& expr) {
  return "reward r for driving(speed: float, collision: bool) {\n    component c = " + expr + "\n}\n";
}

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

bool has_code(const FrontendResult& r, const std::string& code) {
  for (const std::string& c : codes(r)) {
    if (c == code) return true;
  }
  return false;
}

TEST_CASE("nesting 10,000 deep is an error of its own, in every form") {
  const int n = 10000;
  CHECK(has_code(check(wrap(repeat("(", n) + "speed" + repeat(")", n))), "RV0104"));
  CHECK(has_code(check(wrap(repeat("-", n) + "speed")), "RV0104"));
  CHECK(has_code(check(wrap(repeat("not ", n) + "collision")), "RV0104"));
  CHECK(has_code(check(wrap(repeat("[", n) + "1" + repeat("]", n))), "RV0104"));
  CHECK(has_code(check(wrap(repeat("exp(", n) + "1" + repeat(")", n))), "RV0104"));
  CHECK(has_code(check(wrap(repeat("speed ** ", n) + "2")), "RV0104"));
  CHECK(has_code(check(wrap(repeat("if collision then 1.0 else ", n) + "0.0")), "RV0104"));
  CHECK(has_code(check(wrap("speed" + repeat("[0]", n))), "RV0104"));
  std::string blocks = "reward r for driving(collision: bool) {\n" + repeat("if collision {\n", n) +
                       repeat("}\n", n) + "component c = 1.0\n}\n";
  CHECK(has_code(check(blocks), "RV0104"));
}

TEST_CASE("long flat chains are bounded by the tree depth limit") {
  CHECK(has_code(check(wrap("speed" + repeat(" + speed", 100000))), "RV0104"));
  CHECK(has_code(check(wrap("speed" + repeat(" < speed", 5000))), "RV0104"));
  CHECK(has_code(check(wrap(repeat("if collision then 1.0 elif ", 5000) + "collision then 1.0 else 0.0")), "RV0104"));
  CHECK(check(wrap("speed" + repeat(" + speed", 300))).ok());
}

TEST_CASE("a program near the size limit with thousands of statements checks") {
  std::string text = "reward r for driving(speed: float) {\n    let v0 = speed\n";
  int i = 1;
  while (text.size() < 900 * 1024) {
    text += "    let v" + std::to_string(i) + " = v" + std::to_string(i - 1) + " * 1.0001\n";
    ++i;
  }
  text += "    component c = v" + std::to_string(i - 1) + "\n}\n";
  FrontendResult r = check(text);
  CHECK(r.ok());
}

TEST_CASE("random bytes and token soups never crash the front end") {
  rv::Rng rng(7);
  const std::vector<std::string> tokens = {
      "reward", "r", "for", "driving", "(", ")", "{", "}", "speed", ":", "float", "float[4]",
      "let", "component", "total", "=", "if", "then", "elif", "else", "and", "or", "not",
      "+", "-", "*", "/", "//", "%", "**", "<", "<=", "==", "!=", "[", "]", ",", ";", "1",
      "2.5", "1e", "exp", "clip", "std", "action_list", "collision", "#c\n", "\n", "np.exp",
      "return", "x", "&&", "^", "1e999", ".", "True"};
  for (int i = 0; i < 3000; ++i) {
    std::string text;
    if (i % 3 == 0) {
      std::size_t n = rng.below(200);
      for (std::size_t k = 0; k < n; ++k) text += static_cast<char>(rng.below(256));
    } else {
      text = i % 3 == 1 ? "reward r for driving(speed: float, collision: bool, action_list: float[4]) {\n" : "";
      std::size_t n = rng.below(60);
      for (std::size_t k = 0; k < n; ++k) text += tokens[rng.below(tokens.size())] + " ";
      if (i % 3 == 1) text += "\n}\n";
    }
    FrontendResult r = check(text);
    // Either it checked, or it said why; a failure always carries a diagnostic.
    CHECK((r.ok() || r.diags.error_count() > 0));
  }
}

}  // namespace
}  // namespace rv::test
