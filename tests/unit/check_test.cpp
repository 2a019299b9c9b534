// The checker: types, slots, conversions, the lowering of statement-level
// if, and error recovery (several independent errors per run).
#include <doctest/doctest.h>

#include "tests/unit/test_support.h"

namespace rv::test {
namespace {

using checked::Op;

const checked::Program& checked_ok(const FrontendResult& r) {
  REQUIRE_MESSAGE(r.checked, "program did not check");
  return *r.checked;
}

std::string program(const std::string& inputs, const std::string& body,
                    const std::string& env = "driving") {
  return "reward r for " + env + "(" + inputs + ") {\n" + body + "\n}\n";
}

const checked::Local& local_named(const checked::Program& p, const std::string& name) {
  for (const checked::Local& l : p.locals) {
    if (l.name == name) return l;
  }
  FAIL("no local " << name);
  return p.locals.front();
}

TEST_CASE("inputs bind to the schema's slots, slices to their base") {
  FrontendResult r = check(program("speed: float, action_list: float[4], distance: float",
                                   "component c = speed + sum(action_list) + distance"));
  const checked::Program& p = checked_ok(r);
  CHECK(p.slot_count == 19);
  CHECK(p.inputs[0].slot == 6);
  CHECK(p.inputs[1].slot == 12);
  CHECK(p.inputs[2].slot == 18);

  FrontendResult h = check(program("torso_z: float, joint_velocities: float[17], x_velocity: float",
                                   "component c = torso_z + sum(joint_velocities) + x_velocity",
                                   "humanoid"));
  const checked::Program& q = checked_ok(h);
  CHECK(q.inputs[0].slot == 0);
  CHECK(q.inputs[1].slot == 28);
  CHECK(q.inputs[2].slot == 376 + 17);
}

TEST_CASE("numeric types: int arithmetic, promotion, division, powers") {
  FrontendResult r = check(program("episode_step_counter: int, speed: float",
                                   "let a = episode_step_counter // 2\n"
                                   "let b = episode_step_counter / 2\n"
                                   "let c = 2 ** 3\n"
                                   "let d = episode_step_counter + speed\n"
                                   "let e = abs(-3)\n"
                                   "let f = max(1, 2.0)\n"
                                   "component g = a + b + c + d + e + f"));
  const checked::Program& p = checked_ok(r);
  CHECK(local_named(p, "a").value->type == Type::int_());
  CHECK(local_named(p, "b").value->type == Type::float_());
  CHECK(local_named(p, "c").value->type == Type::float_());
  CHECK(local_named(p, "d").value->type == Type::float_());
  CHECK(local_named(p, "d").value->args[0]->op == Op::IntToFloat);
  CHECK(local_named(p, "e").value->type == Type::int_());
  CHECK(local_named(p, "f").value->type == Type::float_());
}

TEST_CASE("vectors: broadcasting, slices, constant indices") {
  FrontendResult r = check(program("observation: float[376]",
                                   "let n = len(observation)\n"
                                   "let last = observation[n - 1]\n"
                                   "let shifted = observation[1:5] - 1\n"
                                   "let tail = observation[-3:]\n"
                                   "component c = last + sum(shifted) + sum(tail)",
                                   "humanoid"));
  const checked::Program& p = checked_ok(r);
  const checked::Expr& last = *local_named(p, "last").value;
  CHECK(last.op == Op::Index);
  CHECK(last.start == 375);
  const checked::Expr& shifted = *local_named(p, "shifted").value;
  CHECK(shifted.type == Type::vector(4));
  CHECK(shifted.args[1]->op == Op::Broadcast);
  const checked::Expr& tail = *local_named(p, "tail").value;
  CHECK(tail.op == Op::Slice);
  CHECK(tail.start == 373);
  CHECK(tail.type == Type::vector(3));
}

TEST_CASE("statement-level if lowers to selects, one per defined name") {
  FrontendResult r = check(program("speed: float, collision: bool",
                                   "if collision {\n component p = -1.0\n let s = 0\n} elif speed < 4.5 {\n"
                                   " component p = -0.5\n let s = 1\n} else {\n component p = 0.0\n let s = 2.5\n}\n"
                                   "component q = s"));
  const checked::Program& p = checked_ok(r);
  REQUIRE(p.components.size() == 2);
  CHECK(p.components[0].name == "p");
  const checked::Expr& merged = *p.locals[p.components[0].local].value;
  CHECK(merged.op == Op::Select);
  CHECK(merged.args[2]->op == Op::Select);  // elif nests in the else arm
  const checked::Expr& s = *local_named(p, "s").value;
  CHECK(s.type == Type::float_());  // int and float branches unify to float
  CHECK(p.total_is_sum);
}

TEST_CASE("the total is the sum of the components when omitted") {
  FrontendResult r1 = check(program("speed: float", "component a = speed\ncomponent b = 2.0 * speed"));
  const checked::Program& p = checked_ok(r1);
  CHECK(p.total_is_sum);
  REQUIRE(p.total);
  CHECK(p.total->op == Op::Add);
  FrontendResult r2 = check(program("speed: float", "component a = speed\ntotal = clip(a, -1.0, 1.0)"));
  const checked::Program& q = checked_ok(r2);
  CHECK_FALSE(q.total_is_sum);
}

TEST_CASE("chained comparisons evaluate the middle operand once") {
  FrontendResult r = check(program("speed: float", "component c = if 1.0 < speed * 2.0 < 3.0 then 1.0 else 0.0"));
  const checked::Program& p = checked_ok(r);
  int temps = 0;
  for (const checked::Local& l : p.locals) temps += l.kind == checked::LocalKind::Temporary;
  CHECK(temps == 1);
}

TEST_CASE("independent errors are all reported in one run") {
  FrontendResult r = check(program("speed: float, spead: float",
                                   "component a = sped\ncomponent b = exp(speed, 1.0)\n"
                                   "component c = speed + true\ncomponent d = std(speed)"));
  CHECK(codes(r) == std::vector<std::string>{"RV1002", "RV1005", "RV2002", "RV2001", "RV2003"});
}

TEST_CASE("an unknown environment is reported and the body still checked") {
  FrontendResult r = check("reward r for nowhere(speed: float) {\n component c = speed + true\n}\n");
  CHECK(codes(r) == std::vector<std::string>{"RV1001", "RV2001"});
}

TEST_CASE("the error count is capped") {
  std::string body;
  for (int i = 0; i < 500; ++i) body += "component c" + std::to_string(i) + " = nope" + std::to_string(i) + "\n";
  FrontendResult r = check(program("speed: float", body));
  CHECK(r.diags.error_count() >= Diagnostics::kMaxErrors);
  CHECK(r.diags.error_count() <= Diagnostics::kMaxErrors + 5);
}

TEST_CASE("lints run only on programs without errors") {
  FrontendResult r = check(program("speed: float, collision: bool", "component c = nope"));
  CHECK(codes(r) == std::vector<std::string>{"RV1005"});
}

TEST_CASE("temperature lint: named temperatures and unit scales are fine") {
  CHECK(codes(check(program("speed: float", "let t = 0.1\ncomponent c = exp(-speed / t)"))).empty());
  CHECK(codes(check(program("speed: float", "component c = exp(-speed)"))).empty());
  CHECK(codes(check(program("speed: float", "component c = exp(-1.0 * speed)"))).empty());
  CHECK(codes(check(program("speed: float", "component c = sigmoid(speed * 3)"))) ==
        std::vector<std::string>{"RV3001"});
  CHECK(codes(check(program("speed: float", "component c = 3.0 * log(speed * 3)"))).empty());
}

}  // namespace
}  // namespace rv::test
