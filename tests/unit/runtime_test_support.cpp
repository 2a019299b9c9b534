#include "compiler/support/random.h"
#include "tests/unit/runtime_test_support.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "compiler/generate/random_program.h"
#include "compiler/syntax/printer.h"
#include "envs/schemas.h"
#include "runtime/interp/interpreter.h"
#include "runtime/jit/compiled_reward.h"
#include "tests/unit/test_support.h"

#include <doctest/doctest.h>

namespace rv::test {

FrontendResult check_generated(const Schema& schema, uint64_t seed, const GeneratorOptions& generator) {
  syntax::Program p = random_program(schema, seed, generator);
  std::string text = syntax::print_program(p);
  SchemaLibrary lib;
  lib.add(schema);
  FrontendOptions options;
  options.lint = false;
  return check_text("generated.rv", text, lib, options);
}

namespace {

double special_float(rv::Rng& rng) {
  static const double values[] = {0.0,
                                  -0.0,
                                  std::numeric_limits<double>::denorm_min(),
                                  -std::numeric_limits<double>::denorm_min(),
                                  std::numeric_limits<double>::min() / 2,
                                  std::numeric_limits<double>::min(),
                                  std::numeric_limits<double>::max(),
                                  -std::numeric_limits<double>::max(),
                                  1e308,
                                  -1e300,
                                  std::numeric_limits<double>::infinity(),
                                  -std::numeric_limits<double>::infinity(),
                                  std::numeric_limits<double>::quiet_NaN(),
                                  1.0,
                                  -1.0,
                                  0.5,
                                  709.8,
                                  -745.2,
                                  9.223372036854775807e18,
                                  -9.3e18};
  return values[rng.below((sizeof values / sizeof values[0]))];
}

}  // namespace

std::vector<double> random_slots(const Schema& schema, rv::Rng& rng) {
  std::vector<double> slots(schema.slot_count);
  auto unit = [&rng]() { return rng.uniform(-1.0, 1.0); };
  for (double& s : slots) {
    int r = static_cast<int>(rng.below(10));
    if (r < 3) s = special_float(rng);
    else if (r < 6) s = unit() * 10.0;
    else if (r < 8) s = std::round(unit() * 20.0);
    else s = unit() * std::pow(10.0, static_cast<double>(rng.below(600)) - 300.0);
  }
  return slots;
}

std::vector<double> soa(const std::vector<std::vector<double>>& envs, uint32_t slots, int stride) {
  std::vector<double> in(static_cast<std::size_t>(slots) * stride, 0.0);
  for (std::size_t i = 0; i < envs.size(); ++i) {
    for (uint32_t s = 0; s < slots; ++s) in[s * stride + i] = envs[i][s];
  }
  return in;
}

bool same_value(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  uint64_t x, y;
  std::memcpy(&x, &a, 8);
  std::memcpy(&y, &b, 8);
  return x == y;
}

uint64_t ulp_distance(double a, double b) {
  if (same_value(a, b) || a == b) return 0;
  if (std::isnan(a) || std::isnan(b) || std::signbit(a) != std::signbit(b)) {
    return std::numeric_limits<uint64_t>::max();
  }
  int64_t x, y;
  std::memcpy(&x, &a, 8);
  std::memcpy(&y, &b, 8);
  return static_cast<uint64_t>(x > y ? x - y : y - x);
}

double eval_on_driving(const std::string& expr, double speed, double steps) {
  FrontendResult r = check("reward r for driving(speed: float, episode_step_counter: int) {\n"
                           "    component c = " + expr + "\n}\n",
                           [] { FrontendOptions o; o.lint = false; return o; }());
  REQUIRE_MESSAGE(r.ok(), expr);
  std::vector<double> slots(19, 0.0);
  slots[6] = speed;
  slots[17] = steps;
  Interpreter interp(*r.checked);
  std::vector<double> want(2), a(2), b(2);
  interp.evaluate(slots, want);
  compile_reward(*r.checked, {OptLevel::O0}).evaluate(slots.data(), a.data());
  compile_reward(*r.checked, {OptLevel::O2}).evaluate(slots.data(), b.data());
  CHECK_MESSAGE(same_value(want[1], a[1]), expr);
  CHECK_MESSAGE(same_value(want[1], b[1]), expr);
  return want[1];
}


}  // namespace rv::test
