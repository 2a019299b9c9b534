// Differential tests of the JIT against the reference interpreter, on
// random well-typed programs and random inputs (including 0, -0,
// subnormals, huge values, inf and NaN): the per-step path agrees bit for
// bit at O0 and O2; the batched path agrees within a few ulp (its exp and
// libmvec's vector log/sin/cos differ from scalar libm in the last bits). Also
// the shape of the code: O0 IR that FastISel selects, the small code
// model, short vector operations written out.
// REVOLVEC_DIFF_PROGRAMS sets the number of programs per schema (default
// 300, for CI); docs/runtime.md gives the command of the long campaign.
#include <doctest/doctest.h>

#include <map>
#include <regex>

#include <cstdlib>

#include "compiler/support/random.h"
#include "compiler/syntax/printer.h"
#include "envs/schemas.h"
#include "runtime/interp/interpreter.h"
#include "runtime/jit/compiled_reward.h"
#include "tests/unit/runtime_test_support.h"
#include "tests/unit/test_support.h"

namespace rv::test {
namespace {

int program_count() {
  const char* env = std::getenv("REVOLVEC_DIFF_PROGRAMS");
  return env ? std::atoi(env) : 300;
}

// The forms the checker writes out in element operations, which the engine
// comparisons below must meet.
const char* const kWrittenOut[] = {"normalize(", "cross(", "angle_between(", "quat_conj(", "quat_mul(",
                                   "quat_rotate(", "quat_to_matrix(", "transform(", "reshape(", "axis=",
                                   "any(", "all(", "count(", "where(", "argmin(", "argmax(", "with_element(",
                                   "], [", ", 0]", "not (", " and ", "[:, ", "success = "};

TEST_CASE("the generator produces programs that check, geometry, matrices and masks among them") {
  std::map<std::string, int> drawn;
  for (const Schema& schema : envs::builtin_schemas().all()) {
    for (uint64_t seed = 0; seed < 400; ++seed) {
      FrontendResult r = check_generated(schema, seed);
      REQUIRE_MESSAGE(r.ok(), schema.name << " seed " << seed << "\n" << r.source->text());
      for (const char* f : kWrittenOut) {
        if (r.source->text().find(f) != std::string::npos) ++drawn[f];
      }
      if (std::regex_search(r.source->text(), std::regex(R"(\[-?[0-9]+:-?[0-9]+:2\])"))) ++drawn["strided slice"];
    }
  }
  for (const char* f : kWrittenOut) {
    CAPTURE(f);
    CHECK(drawn[f] > 0);  // so the engine comparisons below run it
  }
  CHECK(drawn["strided slice"] > 0);
}

void compare_engines(const Schema& schema, uint64_t seed, rv::Rng& rng) {
  FrontendResult r = check_generated(schema, seed);
  REQUIRE(r.ok());
  const checked::Program& p = *r.checked;
  Interpreter interp(p);
  CompiledReward o0 = compile_reward(p, {OptLevel::O0});
  CompiledReward o2 = compile_reward(p, {OptLevel::O2});
  std::size_t n = interp.output_count();
  for (int k = 0; k < 8; ++k) {
    std::vector<double> slots = random_slots(schema, rng);
    std::vector<double> want(n), a(n), b(n);
    interp.evaluate(slots, want);
    o0.evaluate(slots.data(), a.data());
    o2.evaluate(slots.data(), b.data());
    for (std::size_t j = 0; j < n; ++j) {
      INFO(schema.name << " seed " << seed << " output " << j << "\n" << r.source->text());
      REQUIRE(same_value(want[j], a[j]));
      REQUIRE(same_value(want[j], b[j]));
    }
  }
}

TEST_CASE("JIT (O0 and O2) and interpreter agree bit for bit on random programs") {
  rv::Rng rng(42);
  int n = program_count();
  for (const Schema& schema : envs::builtin_schemas().all()) {
    for (int seed = 0; seed < n; ++seed) compare_engines(schema, static_cast<uint64_t>(seed), rng);
  }
}

TEST_CASE("the batched path with scalar libm agrees with the step path bit for bit") {
  rv::Rng rng(7);
  const int n = 37, stride = 40;
  for (const Schema& schema : envs::builtin_schemas().all()) {
    for (uint64_t seed = 1000; seed < 1000 + 80; ++seed) {
      FrontendResult r = check_generated(schema, seed);
      REQUIRE(r.ok());
      CompiledReward jit = compile_reward(*r.checked, {OptLevel::O2, false});
      std::size_t outs = jit.output_count();
      std::vector<std::vector<double>> envs;
      for (int i = 0; i < n; ++i) envs.push_back(random_slots(schema, rng));
      std::vector<double> in = soa(envs, schema.slot_count, stride), out(outs * stride);
      jit.evaluate_batch(in.data(), out.data(), n, stride);
      for (int i = 0; i < n; ++i) {
        std::vector<double> one(outs);
        jit.evaluate(envs[i].data(), one.data());
        for (std::size_t k = 0; k < outs; ++k) {
          REQUIRE_MESSAGE(same_value(one[k], out[k * stride + i]),
                          schema.name << " seed " << seed << " env " << i << " output " << k);
        }
      }
    }
  }
}

// With libmvec the batch entry's log, sin, cos, tanh, atan, atan2, expm1,
// log1p, log2 and log10 are vector functions (4 or, on AVX-512 hosts, 8
// wide) that differ from scalar libm by at most a few ulp, and its exp is
// batch_exp.h's (batch_exp_test.cpp covers it over its whole range); measured
// here per function over inputs across their whole useful range.
TEST_CASE("vector math in the batched path stays within 4 ulp of scalar libm") {
  struct Case {
    const char* call;  // over `speed`
    bool positive;     // needs x > 0: spread over many decades instead
    bool libmvec;      // calls a libmvec function (exp and sigmoid need none)
  };
  const Case cases[] = {{"exp(speed)", false, false},     {"log(speed)", true, true},
                        {"sin(speed)", false, true},      {"cos(speed)", false, true},
                        {"sigmoid(speed)", false, false}, {"softplus(speed)", false, true},
                        {"tanh(speed)", false, true},     {"atan(speed)", false, true},
                        {"atan2(speed, 0.7)", false, true}, {"atan2(-1.5, speed)", false, true},
                        {"expm1(speed)", false, true},    {"log1p(speed)", true, true},
                        {"log2(speed)", true, true},      {"log10(speed)", true, true}};
  rv::Rng rng(3);
  auto u = [&rng]() { return rng.uniform(-700.0, 700.0); };
  const int n = 1024;
  for (const Case& c : cases) {
    std::string text = std::string("reward r for driving(speed: float) {\n    component c = ") + c.call + "\n}\n";
    FrontendResult r = check(text);
    REQUIRE(r.ok());
    CompiledReward jit = compile_reward(*r.checked);
    std::vector<std::vector<double>> envs;
    for (int i = 0; i < n; ++i) {
      std::vector<double> slots(19, 0.0);
      double x = u();
      slots[6] = c.positive ? std::fabs(x) * std::pow(10.0, x / 20.0) : x / 10.0;
      envs.push_back(slots);
    }
    std::vector<double> in = soa(envs, 19, n), out(2 * n);
    jit.evaluate_batch(in.data(), out.data(), n, n);
    uint64_t worst = 0;
    for (int i = 0; i < n; ++i) {
      std::vector<double> one(2);
      jit.evaluate(envs[i].data(), one.data());
      worst = std::max(worst, ulp_distance(one[1], out[n + i]));
    }
    std::string call = c.call;
    CAPTURE(call);
    MESSAGE(call << ": worst " << worst << " ulp");
    CHECK(worst <= 4);
    // ... and the batch entry did call a vector function where it should
    // (softplus goes through log1p).
    CHECK((emit_llvm_ir(*r.checked).find("@_ZGV") != std::string::npos) == c.libmvec);
  }
}

// O0's IR holds none of the operations x86 FastISel cannot select
// (codegen.h), each of which would send its block to SelectionDAG.
TEST_CASE("O0 IR uses only what FastISel selects") {
  const char* unselectable[] = {"@llvm.fabs", "@llvm.floor", "@llvm.ceil", "@llvm.roundeven",
                                "@llvm.copysign", "@llvm.fptosi.sat", " frem "};
  int found_at_o2 = 0;
  for (const Schema& schema : envs::builtin_schemas().all()) {
    for (uint64_t seed = 0; seed < 60; ++seed) {
      FrontendResult r = check_generated(schema, seed);
      REQUIRE(r.ok());
      std::string o0 = emit_llvm_ir(*r.checked, {OptLevel::O0});
      std::string o2 = emit_llvm_ir(*r.checked, {OptLevel::O2});
      for (const char* op : unselectable) {
        CAPTURE(op);
        CHECK(o0.find(op) == std::string::npos);
        found_at_o2 += o2.find(op) != std::string::npos;
      }
    }
  }
  CHECK(found_at_o2 > 0);  // the programs do use those operations
}

// The JIT compiles for the small code model with PIC (jit.cpp,
// program_memory.h): constants and libm are reached PC-relatively, never
// through 64-bit absolute addresses.
TEST_CASE("JIT code uses the small code model") {
  FrontendResult r = check("reward r for driving(speed: float) {\n"
                           "    component c = exp(speed * 0.37) + floor(speed / 3.0)\n}\n");
  REQUIRE(r.ok());
  for (OptLevel level : {OptLevel::O0, OptLevel::O2}) {
    std::string assembly = emit_assembly(*r.checked, {level});
    CAPTURE(assembly);
    CHECK(assembly.find("exp@PLT") != std::string::npos);
    CHECK(assembly.find("(%rip)") != std::string::npos);
    CHECK(assembly.find("$.LCPI") == std::string::npos);  // a constant's absolute address
    CHECK(assembly.find("$exp") == std::string::npos);    // a function's absolute address
  }
}

// Vector operations over a few elements become straight-line code (no loop
// for O2's loop passes, fewer blocks at O0); long ones stay loops.
TEST_CASE("short vector operations are written out, long ones loop") {
  auto step_ir = [](const std::string& text) {
    FrontendResult r = check(text);
    REQUIRE(r.ok());
    std::string ir = emit_llvm_ir(*r.checked, {OptLevel::O0});
    return ir.substr(0, ir.find("_batch("));
  };
  std::string short_ops = step_ir(
      "reward r for driving(action_list: float[4]) {\n"
      "    component c = std(action_list) + sum(action_list * 2) + max(action_list)\n}\n");
  std::string long_ops = step_ir(
      "reward r for humanoid(observation: float[376]) {\n"
      "    component c = sum(observation[0:100])\n}\n");
  CHECK(short_ops.find("\nloop:") == std::string::npos);
  CHECK(long_ops.find("\nloop:") != std::string::npos);
}

}  // namespace
}  // namespace rv::test
