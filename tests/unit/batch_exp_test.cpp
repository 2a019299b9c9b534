// The batch entry's exp (runtime/jit/batch_exp.h): the method against
// glibc's exp over its whole range, the JIT's vector loop against the
// method bit for bit (every lane and the scalar remainder), and what that
// buys: a batched environment's result does not depend on N or on its place.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "compiler/frontend.h"
#include "compiler/support/random.h"
#include "envs/schemas.h"
#include "runtime/jit/batch_exp.h"
#include "runtime/jit/compiled_reward.h"
#include "tests/unit/runtime_test_support.h"
#include "tests/unit/test_support.h"

namespace rv::test {
namespace {

using jit::batch_exp_reference;

// Inputs over the whole range and its edges: every result class (normal,
// subnormal, 0, inf, exactly 1) and the special values.
std::vector<double> exp_inputs(int random_count) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> xs = {0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, -1e-300, 4.9e-324, -4.9e-324,
                            709.782712893384, 709.7827128933841, 709.79, 710.0, 710.5, 1e300, inf,
                            -708.3964185322641, -708.4, -745.1332191019411, -745.2, -746.0, -1e300,
                            -inf, std::numeric_limits<double>::quiet_NaN(), -std::nan("")};
  for (int k = -1100; k <= 1100; ++k) xs.push_back(k * 0.6931471805599453);  // near k ln 2
  rv::Rng rng(11);
  for (int i = 0; i < random_count; ++i) {
    xs.push_back(rng.uniform(-746.0, 710.0));
    if (i % 8 == 0) xs.push_back(rng.uniform(-745.2, -708.3));
    if (i % 8 == 1) xs.push_back(rng.uniform(700.0, 709.8));
    if (i % 8 == 2) xs.push_back(rng.uniform(-1e-3, 1e-3));
  }
  return xs;
}

TEST_CASE("the batch exp is within 1 ulp of glibc's exp over its whole range") {
  uint64_t worst = 0;
  double worst_at = 0;
  long differing = 0;
  std::vector<double> xs = exp_inputs(2'000'000);
  for (double x : xs) {
    double want = std::exp(x), got = batch_exp_reference(x);
    if (std::isnan(want)) {
      REQUIRE_MESSAGE(std::isnan(got), x);
      continue;
    }
    uint64_t d = ulp_distance(want, got);
    differing += d != 0;
    if (d > worst) worst = d, worst_at = x;
  }
  MESSAGE("worst " << worst << " ulp at x = " << worst_at << "; " << differing << " of " << xs.size()
                   << " inputs differ from glibc in the last bit");
  CHECK(worst <= 1);
  CHECK(batch_exp_reference(0.0) == 1.0);
  CHECK(batch_exp_reference(-0.0) == 1.0);
  CHECK(batch_exp_reference(710.0) == std::numeric_limits<double>::infinity());
  CHECK(batch_exp_reference(-746.0) == 0.0);
  CHECK(batch_exp_reference(-745.1332191019411) == 4.9e-324);  // the least subnormal
}

// The batch entry's module in emit_llvm_ir's text (the step entry's comes first).
std::string batch_ir(const std::string& ir) { return ir.substr(ir.find("define void @reward_batch")); }

const char* kExpOfSpeed = "reward r for driving(speed: float) {\n    component c = exp(speed)\n}\n";

TEST_CASE("the JIT's batched exp computes the method bit for bit, in every lane and the remainder") {
  FrontendResult r = check(kExpOfSpeed);
  REQUIRE(r.ok());
  CompiledReward jit = compile_reward(*r.checked);
  std::vector<double> xs = exp_inputs(20'000);
  const long n = static_cast<long>(xs.size());  // not a multiple of the vector width
  REQUIRE(n % 8 != 0);
  std::vector<double> in(19 * static_cast<std::size_t>(n), 0.0), out(2 * static_cast<std::size_t>(n));
  std::copy(xs.begin(), xs.end(), in.begin() + 6 * n);
  jit.evaluate_batch(in.data(), out.data(), n, n);
  for (long i = 0; i < n; ++i) {
    REQUIRE_MESSAGE(same_value(batch_exp_reference(xs[i]), out[n + i]), "x = " << xs[i] << " at " << i);
  }
}

TEST_CASE("the batch entry's exp is inline; without inline_exp it is libmvec's") {
  FrontendResult r = check(kExpOfSpeed);
  REQUIRE(r.ok());
  std::string ir = emit_llvm_ir(*r.checked), batch = batch_ir(ir);
  CHECK(batch.find("@exp(") == std::string::npos);
  CHECK(batch.find("_exp(") == std::string::npos);
  CHECK(batch.find("@llvm.fma.v") != std::string::npos);  // the method, vectorised
  CHECK(ir.substr(0, ir.size() - batch.size()).find("@exp(") != std::string::npos);
  CompileOptions libmvec;
  libmvec.inline_exp = false;
  CHECK(batch_ir(emit_llvm_ir(*r.checked, libmvec)).find("_exp(") != std::string::npos);
}

// Evaluates `n` random environments as one batch, then every `every`-th
// of them alone (N = 1, the scalar loop), and requires the same bits.
void require_place_independent(const CompiledReward& jit, const Schema& schema, int n, int every,
                               rv::Rng& rng, const std::string& what) {
  std::vector<std::vector<double>> envs;
  for (int i = 0; i < n; ++i) envs.push_back(random_slots(schema, rng));
  const std::size_t outs = jit.output_count();
  std::vector<double> in = soa(envs, schema.slot_count, n), out(outs * n);
  jit.evaluate_batch(in.data(), out.data(), n, n);
  for (int i = 0; i < n; i += every) {
    std::vector<double> one(outs);
    jit.evaluate_batch(envs[i].data(), one.data(), 1, 1);
    for (std::size_t k = 0; k < outs; ++k) {
      REQUIRE_MESSAGE(same_value(one[k], out[k * n + i]), what << ": env " << i << " output " << k);
    }
  }
}

// Box 13 uses exp, sqrt and arithmetic only: with the batch exp, each
// environment gets the same bits at N = 1 (the scalar loop) as in a batch of
// 1024 (the vector loop), and the same bits wherever it sits.
TEST_CASE("a batched environment's result does not depend on N or on its place") {
  FrontendResult r = check(read_file(std::string(REVOLVEC_SOURCE_DIR) +
                                     "/examples/paper/box13_revolve_driving.rv"));
  REQUIRE(r.ok());
  rv::Rng rng(5);
  require_place_independent(compile_reward(*r.checked), *envs::builtin_schemas().find("driving"), 1024, 7,
                            rng, "box 13");
}

// On random programs (the differential tests' generator, narrowed to math
// functions that need no libmvec call, exp among few), with the
// default options: where the batch entry calls no libmvec function (`**`
// still calls pow), every lane and the scalar remainder run the same
// operations, so each environment's outputs in a batch of 37 are those of
// the same environment alone, through exp inside vector expressions,
// reductions and conditionals.
TEST_CASE("on random programs without libmvec calls, batched outputs do not depend on the place") {
  GeneratorOptions generator;
  generator.unary_math = {"exp", "exp", "sigmoid", "abs"};  // exp drawn half the time
  generator.binary_math = {"hypot", "min", "max"};
  rv::Rng rng(23);
  int checked_programs = 0, with_exp = 0, skipped = 0;
  for (const Schema& schema : envs::builtin_schemas().all()) {
    for (uint64_t seed = 3000; seed < 3060; ++seed) {
      FrontendResult r = check_generated(schema, seed, generator);
      REQUIRE(r.ok());
      std::string batch = batch_ir(emit_llvm_ir(*r.checked));
      if (batch.find("@_ZGV") != std::string::npos) {
        ++skipped;
        continue;
      }
      ++checked_programs;
      with_exp += batch.find("@llvm.fma.") != std::string::npos;
      std::string what = schema.name + " seed " + std::to_string(seed) + "\n" + r.source->text();
      require_place_independent(compile_reward(*r.checked), schema, 37, 1, rng, what);
    }
  }
  MESSAGE(checked_programs << " programs checked (" << with_exp << " with the written-out exp), " << skipped
                           << " call libmvec");
  CHECK(checked_programs >= 150);
  CHECK(with_exp >= 60);  // 89 of 238 on 2026-12-14
}

}  // namespace
}  // namespace rv::test
