// The canonical printer: parse(print(p)) == p and print is idempotent, for
// every program in the repository and for thousands of random expression
// trees; and the parentheses it chooses on hand-picked cases.
#include <doctest/doctest.h>


#include "compiler/parse/parse.h"
#include "compiler/support/random.h"
#include "compiler/syntax/printer.h"
#include "compiler/syntax/program_key.h"
#include "tests/unit/test_support.h"

namespace rv::test {
namespace {

using namespace syntax;

std::optional<Program> parse_text(const std::string& text) {
  Diagnostics diags;
  SourceFile file("t.rv", text);
  std::optional<Program> p = parse_program(file, diags);
  if (diags.has_errors()) return std::nullopt;
  return p;
}

void check_round_trip(const std::string& text, const std::string& what) {
  std::optional<Program> p = parse_text(text);
  if (!p) return;  // programs with syntax errors are not formatted
  std::string printed = print_program(*p);
  std::optional<Program> again = parse_text(printed);
  REQUIRE_MESSAGE(again, what << ": printed form does not parse:\n" << printed);
  CHECK_MESSAGE(equal(*p, *again), what << ": parse(print(p)) != p\n" << printed);
  CHECK_MESSAGE(print_program(*again) == printed, what << ": print is not idempotent");
}

TEST_CASE("fmt round trip on every program in the repository") {
  std::size_t n = 0;
  for (const auto& p : valid_programs()) {
    check_round_trip(read_file(p), p.string());
    ++n;
  }
  for (const auto& p : files_with_extension(golden_dir() / "fail", ".rv")) {
    if (std::filesystem::is_regular_file(p)) check_round_trip(read_file(p), p.string());
  }
  CHECK(n >= 14);
}

std::string fmt_expr(const std::string& expr) {
  std::optional<Program> p = parse_text("reward r for driving() {\n    component c = " + expr + "\n}\n");
  REQUIRE(p);
  return print_expr(*std::get<ComponentStmt>(p->body.statements[0].node).value);
}

TEST_CASE("parentheses follow the tree, not the source") {
  CHECK(fmt_expr("(a * b) + c") == "a * b + c");
  CHECK(fmt_expr("a + (b + c)") == "a + (b + c)");
  CHECK(fmt_expr("(a + b) + c") == "a + b + c");
  CHECK(fmt_expr("a - (b - c)") == "a - (b - c)");
  CHECK(fmt_expr("(-x) ** 2") == "(-x) ** 2");
  CHECK(fmt_expr("-(x ** 2)") == "-x ** 2");
  CHECK(fmt_expr("(a ** b) ** c") == "(a ** b) ** c");
  CHECK(fmt_expr("a ** (b ** c)") == "a ** b ** c");
  CHECK(fmt_expr("- - x") == "-(-x)");
  CHECK(fmt_expr("(a < b) == c") == "(a < b) == c");
  CHECK(fmt_expr("not (a and b)") == "not (a and b)");
  CHECK(fmt_expr("(not a) and b") == "not a and b");
  CHECK(fmt_expr("1 + (if a then 2 else 3)") == "1 + (if a then 2 else 3)");
  CHECK(fmt_expr("if a then (if b then 1 else 2) else 3") == "if a then (if b then 1 else 2) else 3");
  CHECK(fmt_expr("(v)[0]") == "v[0]");
  CHECK(fmt_expr("(a + b)[1:]") == "(a + b)[1:]");
  CHECK(fmt_expr("f( a , b , )") == "f(a, b)");
  CHECK(fmt_expr("[ 1 , 2 ]") == "[1, 2]");
}

// ---------------------------------------------------------------- random trees

class RandomExpr {
 public:
  explicit RandomExpr(uint32_t seed) : rng_(seed) {}

  ExprPtr make(int depth) {
    auto e = std::make_unique<Expr>();
    int pick = depth <= 0 ? pick_leaf() : static_cast<int>(rng_.below(12));
    switch (pick) {
      case 0: e->node = number(); break;
      case 1: e->node = BoolLit{rng_.below(2) == 0}; break;
      case 2: e->node = Name{names_[rng_.below(names_.size())]}; break;
      case 3: e->node = Unary{static_cast<UnaryOp>(rng_.below(3)), make(depth - 1)}; break;
      case 4: e->node = Binary{static_cast<BinaryOp>(rng_.below(9)), make(depth - 1), make(depth - 1)}; break;
      case 5: {
        Compare c;
        std::size_t n = 2 + rng_.below(2);
        for (std::size_t i = 0; i < n; ++i) c.operands.push_back(make(depth - 1));
        for (std::size_t i = 0; i + 1 < n; ++i) c.ops.push_back(static_cast<CompareOp>(rng_.below(6)));
        e->node = std::move(c);
        break;
      }
      case 6: {
        Call c{names_[rng_.below(names_.size())], {}, {}};
        for (std::size_t i = 0, n = rng_.below(4); i < n; ++i) c.args.push_back(make(depth - 1));
        e->node = std::move(c);
        break;
      }
      case 7: e->node = Index{make(depth - 1), make(depth - 1)}; break;
      case 8: {
        Slice s{make(depth - 1), rng_.below(2) ? make(depth - 1) : nullptr,
                rng_.below(2) ? make(depth - 1) : nullptr};
        e->node = std::move(s);
        break;
      }
      case 9: {
        Conditional c;
        for (std::size_t i = 0, n = 1 + rng_.below(2); i < n; ++i) {
          c.conditions.push_back(make(depth - 1));
          c.values.push_back(make(depth - 1));
        }
        c.otherwise = make(depth - 1);
        e->node = std::move(c);
        break;
      }
      case 10: {
        VectorLit v;
        for (std::size_t i = 0, n = rng_.below(3); i < n; ++i) v.elements.push_back(make(depth - 1));
        e->node = std::move(v);
        break;
      }
      default: e->node = number(); break;
    }
    return e;
  }

 private:
  rv::Rng rng_;
  std::vector<std::string> names_{"a", "speed", "exp", "clip", "v", "x_1"};

  int pick_leaf() { return static_cast<int>(rng_.below(3)); }
  NumberLit number() {
    static const char* floats[] = {"0.5", "1.0", "2.5e-3", "1e9", "3.25"};
    if (rng_.below(2)) {
      int v = static_cast<int>(rng_.below(1000));
      return NumberLit{std::to_string(v), true, static_cast<double>(v), v};
    }
    return NumberLit{floats[rng_.below(5)], false, 0.0, 0};
  }
};

TEST_CASE("fmt round trip on random expression trees") {
  RandomExpr gen(20261213);
  for (int i = 0; i < 3000; ++i) {
    ExprPtr e = gen.make(1 + i % 6);
    std::string text = print_expr(*e);
    std::optional<Program> p = parse_text("reward r for driving() {\n    component c = " + text + "\n}\n");
    REQUIRE_MESSAGE(p, "does not parse: " << text);
    const Expr& back = *std::get<ComponentStmt>(p->body.statements[0].node).value;
    CHECK_MESSAGE(equal(*e, back), "round trip changed the tree: " << text << " -> " << print_expr(back));
  }
}

}  // namespace
}  // namespace rv::test

namespace rv::test {
namespace {

std::string key_of(const std::string& text) {
  std::optional<syntax::Program> p = parse_text(text);
  REQUIRE(p);
  return syntax::program_key(std::move(*p));
}

TEST_CASE("program keys ignore what does not change the reward, and nothing else") {
  std::string base = "reward a for loop(speed: float, collision: bool) {\n  let t = 2.0\n"
                     "  component fast = exp(-abs(speed - 9.75) / t)\n  component crash = if collision then -1.0 else 0.0\n}\n";
  std::string noisy = "# an echo of the parent, reformatted\nreward other_name for loop(collision: bool,  # crashes\n"
                      "    speed: float) {\n\n  let t = 2.0   # temperature\n  component fast = exp(-abs(speed - 9.75) / (t))\n"
                      "  # the crash term\n  component crash = if collision then -1.0 else 0.0\n}\n# end\n";
  CHECK(key_of(base) == key_of(noisy));
  CHECK(key_of(base).find("reward _ for loop(collision: bool, speed: float)") != std::string::npos);
  std::string other_constant = base;
  other_constant.replace(other_constant.find("2.0"), 3, "2.5");
  CHECK(key_of(base) != key_of(other_constant));
  std::string other_env = base;
  other_env.replace(other_env.find("for loop"), 8, "for driving");
  CHECK(key_of(base) != key_of(other_env));
  std::string renamed_component = base;
  renamed_component.replace(renamed_component.find("fast ="), 4, "quick");
  CHECK(key_of(base) != key_of(renamed_component));
}

}  // namespace
}  // namespace rv::test
