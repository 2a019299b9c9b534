// The parser and AST builder: precedence, associativity, folding of
// `else if`, comments, number spelling, and the error productions.
#include <doctest/doctest.h>

#include "compiler/parse/parse.h"
#include "compiler/syntax/printer.h"
#include "tests/unit/test_support.h"

namespace rv::test {
namespace {

using namespace syntax;

// Parses `expr` as the value of a component and returns its syntax tree.
const Expr& parse_expr(const std::string& expr, std::optional<Program>& holder) {
  Diagnostics diags;
  SourceFile file("t.rv", "reward r for driving(speed: float) {\n    component c = " + expr + "\n}\n");
  holder = parse_program(file, diags);
  REQUIRE_MESSAGE(holder, expr);
  return *std::get<ComponentStmt>(holder->body.statements.at(0).node).value;
}

TEST_CASE("precedence and associativity") {
  std::optional<Program> p;
  const Expr& neg_pow = parse_expr("-x ** 2", p);
  REQUIRE(neg_pow.as<Unary>());
  CHECK(neg_pow.as<Unary>()->operand->as<Binary>()->op == BinaryOp::Pow);

  const Expr& pow_right = parse_expr("a ** b ** c", p);
  CHECK(pow_right.as<Binary>()->rhs->as<Binary>()->op == BinaryOp::Pow);

  const Expr& sub_left = parse_expr("a - b - c", p);
  CHECK(sub_left.as<Binary>()->lhs->as<Binary>()->op == BinaryOp::Sub);
  CHECK(sub_left.as<Binary>()->rhs->as<Name>()->name == "c");

  const Expr& mul_over_add = parse_expr("a + b * c", p);
  CHECK(mul_over_add.as<Binary>()->op == BinaryOp::Add);
  CHECK(mul_over_add.as<Binary>()->rhs->as<Binary>()->op == BinaryOp::Mul);

  const Expr& not_compare = parse_expr("not a == b", p);
  CHECK(not_compare.as<Unary>()->op == UnaryOp::Not);
  CHECK(not_compare.as<Unary>()->operand->as<Compare>());

  const Expr& and_or = parse_expr("a or b and c", p);
  CHECK(and_or.as<Binary>()->op == BinaryOp::Or);
  CHECK(and_or.as<Binary>()->rhs->as<Binary>()->op == BinaryOp::And);

  const Expr& chain = parse_expr("1.0 < z <= 2.0", p);
  REQUIRE(chain.as<Compare>());
  CHECK(chain.as<Compare>()->operands.size() == 3);
  CHECK(chain.as<Compare>()->ops == std::vector{CompareOp::Lt, CompareOp::Le});

  const Expr& pow_neg_exponent = parse_expr("2 ** -x", p);
  CHECK(pow_neg_exponent.as<Binary>()->rhs->as<Unary>()->op == UnaryOp::Neg);

  const Expr& subscripts = parse_expr("v[1:3][0]", p);
  REQUIRE(subscripts.as<Index>());
  CHECK(subscripts.as<Index>()->base->as<Slice>());
}

TEST_CASE("`else if` folds into elif; a parenthesised conditional does not") {
  std::optional<Program> p;
  const Expr& folded = parse_expr("if a then 1 else if b then 2 else 3", p);
  CHECK(folded.as<Conditional>()->conditions.size() == 2);
  CHECK(folded.as<Conditional>()->otherwise->as<NumberLit>());

  const Expr& elif = parse_expr("if a then 1 elif b then 2 else 3", p);
  CHECK(elif.as<Conditional>()->conditions.size() == 2);

  const Expr& kept = parse_expr("if a then 1 else (if b then 2 else 3)", p);
  CHECK(kept.as<Conditional>()->conditions.size() == 1);
  CHECK(kept.as<Conditional>()->otherwise->as<Conditional>());
}

TEST_CASE("number literals keep a canonical spelling") {
  std::optional<Program> p;
  CHECK(parse_expr("1.", p).as<NumberLit>()->text == "1.0");
  CHECK(parse_expr(".5", p).as<NumberLit>()->text == "0.5");
  CHECK(parse_expr("2E+3", p).as<NumberLit>()->text == "2e3");
  CHECK(parse_expr("1.e-5", p).as<NumberLit>()->text == "1.0e-5");
  CHECK(parse_expr("007", p).as<NumberLit>()->text == "7");
  CHECK(parse_expr("007", p).as<NumberLit>()->is_int);
  CHECK(parse_expr("2.5", p).as<NumberLit>()->value == 2.5);
  CHECK(parse_expr("1e-5", p).as<NumberLit>()->value == 1e-5);
  CHECK(parse_expr("True", p).as<BoolLit>()->value);
}

TEST_CASE("comments attach to statements, parameters and blocks") {
  Diagnostics diags;
  SourceFile file("t.rv",
                  "# header\n"
                  "reward r for driving(\n"
                  "    speed: float,  # m/s\n"
                  "    # the crash flag\n"
                  "    collision: bool,\n"
                  ") {\n"
                  "    # leading\n"
                  "    let a = 1.0  # trailing\n"
                  "\n"
                  "    component c = a *\n"
                  "        # inside the expression\n"
                  "        speed\n"
                  "    # closing\n"
                  "}\n"
                  "# after\n");
  std::optional<Program> p = parse_program(file, diags);
  REQUIRE(p);
  CHECK(p->leading_comments == std::vector<std::string>{" header"});
  CHECK(p->params[0].comments.trailing == " m/s");
  CHECK(p->params[1].comments.leading == std::vector<std::string>{" the crash flag"});
  const Stmt& let = p->body.statements[0];
  CHECK(let.comments.leading == std::vector<std::string>{" leading"});
  CHECK(let.comments.trailing == " trailing");
  const Stmt& comp = p->body.statements[1];
  CHECK(comp.comments.blank_line_before);
  CHECK(comp.comments.leading == std::vector<std::string>{" inside the expression"});
  CHECK(p->body.closing_comments == std::vector<std::string>{" closing"});
  CHECK(p->trailing_comments == std::vector<std::string>{" after"});
}

TEST_CASE("error productions give targeted diagnostics and keep checking") {
  CHECK(codes(check("reward r for driving(speed: float) {\n x = speed\n component c = x\n}\n")) ==
        std::vector<std::string>{"RV0106"});
  CHECK(codes(check("reward r for driving(speed: float) {\n component c = 1.0 if speed > 1.0 else 0.0\n}\n")) ==
        std::vector<std::string>{"RV0108"});
  CHECK(codes(check("reward r for driving(speed: float, collision: bool) {\n component c = if !collision then speed ^ 2 else 0.0\n}\n")) ==
        std::vector<std::string>{"RV0105", "RV0105"});
  // The error production's replacement is the right rewrite.
  FrontendResult r = check("reward r for driving(speed: float) {\n component c = 1.0 if speed > 1.0 else 0.0\n}\n");
  REQUIRE(r.diags.sorted().size() == 1);
  CHECK(r.diags.sorted()[0].replacement == "if speed > 1.0 then 1.0 else 0.0");
}

TEST_CASE("after a syntax error each statement is parsed on its own, and what parsed is checked") {
  FrontendResult r = check("reward r for driving(speed: float) {\n let a = (speed\n let b = speed *\n component c = nope\n"
                           " component d = a + b\n}\n");
  CHECK_FALSE(r.checked);
  // One error per broken statement, then the checker on the statements that
  // parsed: `nope` is unknown, `a` and `b` (whose statements broke) are not.
  CHECK(codes(r) == std::vector<std::string>{"RV0101", "RV0101", "RV1005"});
  CHECK(r.syntax->partial);
  CHECK(r.syntax->unparsed_names == std::vector<std::string>{"a", "b"});
  CHECK(r.syntax->body.statements.size() == 2);
}

TEST_CASE("the token dump lists every token") {
  SourceFile file("t.rv", "reward r for driving() { total = 1 }");
  std::string dump = dump_tokens(file);
  CHECK(dump.find("REWARD reward") != std::string::npos);
  CHECK(dump.find("INT 1") != std::string::npos);
}

}  // namespace
}  // namespace rv::test
