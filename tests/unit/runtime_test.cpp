// Runtime: hand-computed edge cases of the semantics (both engines), the
// non-finite policy, component statistics, the compile cache, threads, and
// memory that stays flat over 10,000 compile/free cycles.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>

#include "envs/schemas.h"
#include "runtime/interp/interpreter.h"
#include "runtime/jit/compiled_reward.h"
#include "runtime/nonfinite.h"
#include "runtime/reward_evaluator.h"
#include "runtime/stats/component_stats.h"
#include "tests/unit/runtime_test_support.h"
#include "tests/unit/test_support.h"

namespace rv::test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double eval(const std::string& expr, double speed = 0.0, double steps = 0.0) {
  return eval_on_driving(expr, speed, steps);
}

TEST_CASE("geometry built-ins: hand-computed values, and quat_rotate as MuJoCo's mju_rotVecQuat") {
  CHECK(eval("normalize([3.0, 4.0])[0]") == doctest::Approx(0.6));
  CHECK(eval("sum(normalize([0.0, 0.0, 0.0]))") == 0.0);  // a zero vector stays zero
  CHECK(eval("cross([1.0, 0.0, 0.0], [0.0, 1.0, 0.0])[2]") == 1.0);
  CHECK(eval("cross([1.0, 2.0, 3.0], [4.0, 5.0, 6.0])[0]") == -3.0);
  CHECK(eval("cross([1.0, 2.0, 3.0], [4.0, 5.0, 6.0])[1]") == 6.0);
  CHECK(eval("angle_between([1.0, 0.0], [0.0, 2.0])") == doctest::Approx(M_PI / 2));
  CHECK(eval("angle_between([1.0, 1.0], [2.0, 2.0])") == doctest::Approx(0.0).epsilon(1e-7));
  CHECK(eval("angle_between([1.0, 0.0], [-1.0, 0.0])") == doctest::Approx(M_PI));
  CHECK(eval("quat_conj([0.5, 0.5, -0.5, 0.5])[2]") == 0.5);
  // q * conj(q) is the identity rotation (1, 0, 0, 0) for a unit q.
  const std::string q = "[0.32163376045133846, -0.53605626741889745, 0.75047877438645638, 0.21442250696755899]";
  CHECK(eval("quat_mul(" + q + ", quat_conj(" + q + "))[0]") == doctest::Approx(1.0));
  CHECK(eval("quat_mul(" + q + ", quat_conj(" + q + "))[3]") == doctest::Approx(0.0).scale(1.0));
  // mju_rotVecQuat(v = (0.4, -1.2, 2.5), q) in MuJoCo 2.2 gives these.
  const std::string v = "[0.4, -1.2, 2.5]";
  CHECK(eval("quat_rotate(" + q + ", " + v + ")[0]") == doctest::Approx(1.6758620689655168).epsilon(1e-14));
  CHECK(eval("quat_rotate(" + q + ", " + v + ")[1]") == doctest::Approx(1.0000000000000002).epsilon(1e-14));
  CHECK(eval("quat_rotate(" + q + ", " + v + ")[2]") == doctest::Approx(-2.0103448275862075).epsilon(1e-14));
  // Rotating back by the conjugate gives v again.
  CHECK(eval("quat_rotate(quat_conj(" + q + "), quat_rotate(" + q + ", " + v + "))[2]") == doctest::Approx(2.5));
}

TEST_CASE("integer semantics: floor division, remainder, division by zero, overflow") {
  CHECK(eval("float(7 // 2)") == 3.0);
  CHECK(eval("float(-7 // 2)") == -4.0);
  CHECK(eval("float(7 // -2)") == -4.0);
  CHECK(eval("float(-7 % 3)") == 2.0);
  CHECK(eval("float(7 % -3)") == -2.0);
  CHECK(eval("float(episode_step_counter // 0)", 0, 5) == 0.0);
  CHECK(eval("float(episode_step_counter % 0)", 0, 5) == 0.0);
  CHECK(eval("float((-9223372036854775807 - 1) // -1)") == -9223372036854775808.0);
  CHECK(eval("float(9223372036854775807 + 1)") == -9223372036854775808.0);
  CHECK(eval("float(abs(-9223372036854775807 - 1))") == -9223372036854775808.0);
  CHECK(eval("float(int(speed))", 1e30) == 9223372036854775807.0);
  CHECK(eval("float(int(speed))", -1e30) == -9223372036854775808.0);
  CHECK(eval("float(int(speed))", kNaN) == 0.0);
  CHECK(eval("float(int(speed))", -2.9) == -2.0);
  CHECK(eval("float(episode_step_counter)", 0, kNaN) == 0.0);  // an int slot holding NaN
}

TEST_CASE("float semantics: min/max with NaN, sign, mod, rounding, squares") {
  CHECK(std::isnan(eval("min(speed, 1.0)", kNaN)));
  CHECK(std::isnan(eval("max(1.0, speed)", kNaN)));
  CHECK(std::isnan(eval("clip(speed, -1.0, 1.0)", kNaN)));
  CHECK(eval("clip(speed, -1.0, 1.0)", 5.0) == 1.0);
  CHECK(eval("sign(speed)", -3.0) == -1.0);
  CHECK(std::isnan(eval("sign(speed)", kNaN)));
  CHECK(eval("speed % 3.0", -7.0) == 2.0);
  CHECK(eval("speed % -3.0", 7.0) == -2.0);
  CHECK(std::isnan(eval("speed % 0.0", 7.0)));
  CHECK(eval("speed // 2.0", -7.0) == -4.0);
  CHECK(eval("round(speed)", 2.5) == 2.0);
  CHECK(eval("round(speed)", 3.5) == 4.0);
  CHECK(eval("round(speed)", -0.5) == 0.0);
  CHECK(eval("speed ** 2", 3.0) == 9.0);
  CHECK(eval("speed ** 0.5", 9.0) == 3.0);
  CHECK(eval("softplus(speed)", 1000.0) == 1000.0);  // no overflow
  CHECK(eval("softplus(speed)", -1000.0) == 0.0);
  CHECK(eval("sigmoid(speed)", 0.0) == 0.5);
  CHECK(eval("relu(speed)", -2.0) == 0.0);
  CHECK(std::isinf(eval("exp(speed)", 1000.0)));
  CHECK(std::isnan(eval("log(speed)", -1.0)));
  CHECK(eval("1.0 / speed", 0.0) == kInf);
  CHECK(eval("if speed != speed then 1.0 else 0.0", kNaN) == 1.0);  // NaN != NaN
  CHECK(eval("if speed == speed then 1.0 else 0.0", kNaN) == 0.0);
}

TEST_CASE("reductions and bool slots") {
  FrontendResult r = check("reward r for driving(action_list: float[4], collision: bool) {\n"
                           "    component s = sum(action_list)\n    component m = mean(action_list)\n"
                           "    component v = var(action_list)\n    component d = std(action_list)\n"
                           "    component n = norm(action_list)\n    component p = prod(action_list)\n"
                           "    component lo = min(action_list)\n    component hi = max(action_list)\n"
                           "    component c = float(collision)\n}\n");
  REQUIRE(r.ok());
  std::vector<double> slots(19, 0.0);
  slots[7] = kNaN;  // a bool slot holding NaN is true (nonzero)
  double v[] = {1.0, 2.0, 3.0, 4.0};
  std::copy(v, v + 4, slots.begin() + 12);
  std::vector<double> out(10), jit(10);
  Interpreter(*r.checked).evaluate(slots, out);
  compile_reward(*r.checked).evaluate(slots.data(), jit.data());
  CHECK(out[1] == 10.0);
  CHECK(out[2] == 2.5);
  CHECK(out[3] == 1.25);
  CHECK(out[4] == std::sqrt(1.25));
  CHECK(out[5] == std::sqrt(30.0));
  CHECK(out[6] == 24.0);
  CHECK(out[7] == 1.0);
  CHECK(out[8] == 4.0);
  CHECK(out[9] == 1.0);
  for (int k = 0; k < 10; ++k) CHECK(same_value(out[k], jit[k]));
}

TEST_CASE("non-finite policy: bound, zero, error, with counts") {
  std::vector<NonFiniteCounts> counts(3);
  std::vector<double> out{kNaN, kInf, -kInf};
  CHECK_FALSE(apply_nonfinite_policy(out, {NonFinitePolicy::Bound, 10.0}, counts));
  CHECK(out == std::vector<double>{0.0, 10.0, -10.0});
  CHECK(counts[0].nan == 1);
  CHECK(counts[1].pos_inf == 1);
  CHECK(counts[2].neg_inf == 1);
  out = {kNaN, 1.0, -kInf};
  CHECK_FALSE(apply_nonfinite_policy(out, {NonFinitePolicy::Zero, 10.0}, counts));
  CHECK(out == std::vector<double>{0.0, 1.0, 0.0});
  CHECK(counts[0].total() == 2);
  out = {1.0, 2.0, 3.0};
  CHECK(apply_nonfinite_policy(out, {NonFinitePolicy::Error, 10.0}, counts));
  out = {1.0, kNaN, 3.0};
  std::vector<std::string> names{"total", "speed_reward", "x"};
  CHECK_THROWS_WITH_AS(apply_nonfinite_policy(out, {NonFinitePolicy::Error, 1.0}, counts, names),
                       "reward output `speed_reward` is nan", NonFiniteReward);
  CHECK(parse_nonfinite_policy("bound") == NonFinitePolicy::Bound);
  CHECK_FALSE(parse_nonfinite_policy("clamp"));
}

TEST_CASE("component statistics: per episode, over the run, at checkpoints") {
  ComponentStats stats({"total", "a"}, 2);
  auto step = [&](double t, double a) { stats.add_step(std::vector<double>{t, a}); };
  step(1, 10);
  step(3, 20);
  stats.end_episode();  // episode sums 4, 30
  step(-1, 0);
  stats.end_episode();  // -1, 0 -> checkpoint after two episodes
  step(5, 5);
  stats.end_episode();
  stats.checkpoint();   // the partial interval
  stats.end_episode();  // empty: ignored
  REQUIRE(stats.episodes().size() == 3);
  CHECK(stats.episodes()[0][1].sum == 30);
  CHECK(stats.run()[0].min == -1);
  CHECK(stats.run()[0].max == 5);
  CHECK(stats.run()[1].mean() == doctest::Approx(35.0 / 4));
  REQUIRE(stats.checkpoints().size() == 2);
  CHECK(stats.checkpoints()[0].episodes == 2);
  CHECK(stats.checkpoints()[0].mean_episode_sum[0] == doctest::Approx(1.5));
  CHECK(stats.checkpoints()[0].step_values[1].max == 20);
  CHECK(stats.checkpoints()[1].mean_episode_sum[1] == 5);
  nlohmann::json j = nlohmann::json::parse(stats.to_json());
  CHECK(j["outputs"]["a"]["episode_sums"] == nlohmann::json::array({30.0, 0.0, 5.0}));
  CHECK_THROWS_AS(stats.add_step(std::vector<double>{1.0}), std::invalid_argument);
}

TEST_CASE("the compile cache returns the same code for the same program") {
  FrontendResult r = check("reward r for driving(speed: float) {\n    component c = speed * 1.5\n}\n");
  JitStats before = jit_stats();
  CompiledReward a = compile_reward(*r.checked);
  CompiledReward b = compile_reward(*r.checked);
  CHECK((a.step_function() == b.step_function()));
  CHECK(jit_stats().cache_hits == before.cache_hits + 1);
  CompiledReward c = compile_reward(*r.checked, {OptLevel::O0});
  CHECK((c.step_function() != a.step_function()));
  CHECK(a.output_names() == std::vector<std::string>{"total", "c"});
  CompiledReward moved = std::move(a);
  double slots[19] = {};
  slots[6] = 2.0;
  double out[2];
  moved.evaluate(slots, out);
  CHECK(out[0] == 3.0);
}

TEST_CASE("threads share one compiled reward and compile concurrently") {
  FrontendResult r = check_file((source_dir() / "examples/paper/box13_revolve_driving.rv").string(),
                                envs::builtin_schemas());
  REQUIRE(r.ok());
  CompiledReward shared = compile_reward(*r.checked);
  std::vector<double> slots(19, 0.0);
  slots[6] = 9.5;
  std::vector<double> want(6);
  shared.evaluate(slots.data(), want.data());
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      std::vector<double> out(6);
      for (int i = 0; i < 20000; ++i) {
        shared.evaluate(slots.data(), out.data());
        if (out != want) ++mismatches;
      }
      FrontendResult mine = check("reward r for driving(speed: float) {\n    component c = speed * " +
                                  std::to_string(t + 2) + ".0\n}\n");
      CompiledReward own = compile_reward(*mine.checked);
      own.evaluate(slots.data(), out.data());
      if (out[0] != 9.5 * (t + 2)) ++mismatches;
    });
  }
  for (std::thread& t : threads) t.join();
  CHECK(mismatches == 0);
}

std::size_t resident_kb() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return pages_resident * 4;
}

TEST_CASE("compiling and freeing 10,000 programs keeps memory flat") {
  const Schema& schema = *envs::builtin_schemas().find("driving");
  (void)schema;
  auto cycle = [](int i) {
    FrontendResult r = check("reward r for driving(speed: float, action_list: float[4]) {\n"
                             "    let t = " + std::to_string(i) + ".5\n"
                             "    component c = exp(-std(action_list) / t) + speed / t\n}\n");
    REQUIRE(r.ok());
    CompiledReward c = compile_reward(*r.checked, {OptLevel::O0});
    double slots[19] = {};
    double out[2];
    c.evaluate(slots, out);
  };
  for (int i = 0; i < 1000; ++i) cycle(i);  // warm up allocators and caches
  std::size_t warm = resident_kb();
  std::size_t live = jit_stats().live;
  for (int i = 1000; i < 10000; ++i) cycle(i);
  std::size_t after = resident_kb();
  MESSAGE("resident after 1000 cycles: " << warm << " kB, after 10000: " << after << " kB");
  CHECK(jit_stats().live == live);
  CHECK(after < warm + 16 * 1024);  // under 2 kB per cycle for 9000 cycles
}

}  // namespace
}  // namespace rv::test

namespace rv::test {
namespace {

TEST_CASE("a reward evaluator applies the policy, counts, and records statistics") {
  FrontendResult r = check("reward r for driving(speed: float) {\n    component a = 1.0 / speed\n"
                           "    component b = speed\n}\n");
  REQUIRE(r.ok());
  CompiledReward c = compile_reward(*r.checked);
  RewardEvaluator eval(c, {NonFinitePolicy::Bound, 100.0}, 1);
  std::vector<double> slots(19, 0.0);
  slots[6] = 0.0;  // 1 / 0 = inf: replaced by the bound, and so is the total
  CHECK(eval.step(slots) == 100.0);
  CHECK(eval.outputs()[1] == 100.0);
  slots[6] = 2.0;
  CHECK(eval.step(slots) == 2.5);
  eval.end_episode();
  CHECK(eval.nonfinite_replacements() == 2);
  CHECK(eval.nonfinite_counts()[1].pos_inf == 1);
  CHECK(eval.stats().episodes().size() == 1);
  CHECK(eval.stats().run()[2].max == 2.0);
  CHECK(eval.stats().checkpoints().size() == 1);
  CHECK_THROWS_AS(eval.step(std::vector<double>(3)), std::invalid_argument);
}

}  // namespace
}  // namespace rv::test
