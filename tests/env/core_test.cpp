// The environment interface: spaces, action validation, the registry, and
// that every registered environment fills exactly its schema's variables.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "envs/registry.h"
#include "envs/schemas.h"

namespace rv::envs {
namespace {

TEST_CASE("spaces describe themselves") {
  CHECK(Space::box(17, -0.4, 0.4).describe() == "Box(-0.4, 0.4, 17)");
  CHECK(Space::discrete(66).describe() == "Discrete(66)");
  CHECK(Space::discrete(66).action_size() == 1);
  CHECK(Space::box({0, -1}, {1, 1}).describe() == "Box(2 values, per-value bounds)");
}

TEST_CASE("the registry lists every built-in task and rejects unknown names") {
  CHECK(builtin_task_names() == "driving, humanoid, door, loop, pendulum");
  for (const auto& t : builtin_tasks()) {
    CAPTURE(t->name());
    CHECK(t->builtin());
    CHECK(builtin_schemas().find(t->name()));
    CHECK(!t->info().aspects.empty());
    CHECK(!t->info().fitness.empty());
    CHECK(t->info().max_episode_steps > 0);
    CHECK(t->expert_program().find("for " + t->name()) != std::string::npos);
    CHECK(t->reference() == t->name());
  }
  CHECK(find_builtin("loop")->spec().task.variant_of == "driving");
  CHECK(find_builtin("loop")->code() == find_builtin("driving")->code());
  CHECK_THROWS_WITH_AS(make_env("nowhere"),
                       "`nowhere` is neither a built-in task (driving, humanoid, door, loop, pendulum) nor a task folder",
                       TaskError);
}

TEST_CASE("every environment fills its schema's slots and validates actions") {
  for (const auto& t : builtin_tasks()) {
    CAPTURE(t->name());
    std::unique_ptr<Env> env = t->make_env();
    CHECK(env->name() == t->name());
    CHECK(env->variable_count() == builtin_schemas().find(t->name())->slot_count);
    CHECK_THROWS_AS(env->step(std::vector<double>(env->action_space().action_size(), 0.0)),
                    std::logic_error);  // before reset
    env->reset(1);
    std::vector<double> action(env->action_space().action_size(), 0.0);
    std::vector<double> wrong(action.size() + 1, 0.0);
    CHECK_THROWS_WITH_AS(env->step(wrong), doctest::Contains("action has"), std::invalid_argument);
    action[0] = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH_AS(env->step(action), doctest::Contains("not a finite number"),
                         std::invalid_argument);
    action[0] = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(env->step(action), std::invalid_argument);
    if (env->action_space().kind == SpaceKind::Discrete) {
      for (double bad : {-1.0, 0.5, static_cast<double>(env->action_space().n)}) {
        action[0] = bad;
        CHECK_THROWS_WITH_AS(env->step(action), doctest::Contains("is not an index"),
                             std::invalid_argument);
      }
    }
    action[0] = 0.0;
    CHECK_NOTHROW(env->step(action));
    CHECK(env->episode_step() == 1);
    for (double v : env->variables()) CHECK(std::isfinite(v));
    for (double v : env->observation()) CHECK(std::isfinite(v));
  }
}

// An environment that declares the driving variables wrongly.
class MisdeclaredEnv final : public Env {
 public:
  explicit MisdeclaredEnv(std::vector<VariableDecl> decls, std::size_t slots)
      : Env(find_builtin("driving")->spec_pointer(), stated_action_space(find_builtin("driving")->spec()), 1, slots) {
    check_schema(decls);
  }
  double expert_reward() const override { return 0; }
  double step_seconds() const override { return 1; }
  std::span<const double> scene() const override { return {}; }
  std::span<const double> state() const override { return {}; }
  void restore_for_render(std::span<const double>, std::span<const double>) override {}

 protected:
  void do_reset(uint64_t) override {}
  StepResult do_step(std::span<const double>) override { return {}; }
};

TEST_CASE("an environment whose variables differ from its schema is refused at construction") {
  std::vector<VariableDecl> right = {
      {"curr_x", 1}, {"curr_y", 1}, {"vx", 1}, {"vy", 1}, {"yaw", 1}, {"pitch", 1},
      {"speed", 1}, {"collision", 1}, {"min_pos", 1}, {"angular_velocity_x", 1},
      {"angular_velocity_y", 1}, {"angular_velocity_z", 1}, {"action_list", 4},
      {"total_step_counter", 1}, {"episode_step_counter", 1}, {"distance", 1}};
  CHECK_NOTHROW(MisdeclaredEnv(right, 19));
  auto swapped = right;
  std::swap(swapped[0], swapped[1]);
  CHECK_THROWS_WITH_AS(MisdeclaredEnv(swapped, 19),
                       "the simulator of `driving` does not match envs/driving/schema.toml: variable 0 is "
                       "`curr_y` (1 slots) in the environment, `curr_x` (1 slots) in the schema",
                       std::logic_error);
  auto short_list = right;
  short_list[12].size = 3;
  CHECK_THROWS_AS(MisdeclaredEnv(short_list, 19), std::logic_error);
  right.pop_back();
  CHECK_THROWS_WITH_AS(MisdeclaredEnv(right, 18), doctest::Contains("15 variables declared"), std::logic_error);
  CHECK_THROWS_WITH_AS(MisdeclaredEnv(short_list, 18), doctest::Contains("variable 12"), std::logic_error);
}

// One episode's variables, concatenated, under a fixed action pattern.
std::vector<double> episode_trace(Env& env, uint64_t seed, int steps) {
  env.reset(seed);
  std::vector<double> trace;
  std::vector<double> action(env.action_space().action_size(), 0.0);
  for (int t = 0; t < steps && !env.episode_over(); ++t) {
    for (std::size_t i = 0; i < action.size(); ++i) {
      action[i] = env.action_space().kind == SpaceKind::Discrete ? (t * 7 + 16) % 66
                                                                 : 0.3 * std::sin(0.2 * t + static_cast<double>(i));
    }
    env.step(action);
    trace.insert(trace.end(), env.variables().begin(), env.variables().end());
  }
  return trace;
}

TEST_CASE("instances in parallel threads give the serial results bit for bit") {
  for (const char* name : {"humanoid", "door", "driving"}) {
    CAPTURE(name);
    std::unique_ptr<Env> serial = make_env(name);
    std::vector<double> expected = episode_trace(*serial, 3, 15);
    std::vector<std::vector<double>> got(2);
    std::vector<std::thread> workers;
    for (int w = 0; w < 2; ++w) {
      workers.emplace_back([&, w] {
        std::unique_ptr<Env> env = make_env(name);  // one instance per thread
        got[w] = episode_trace(*env, 3, 15);
      });
    }
    for (std::thread& t : workers) t.join();
    for (const auto& g : got) {
      REQUIRE(g.size() == expected.size());
      CHECK(std::memcmp(g.data(), expected.data(), g.size() * sizeof(double)) == 0);
    }
  }
}

TEST_CASE("the variable and observation arrays keep their address across steps") {
  for (const auto& t : builtin_tasks()) {
    std::unique_ptr<Env> env = t->make_env();
    const double* vars = env->variables().data();
    const double* obs = env->observation().data();
    env->reset(0);
    env->step(std::vector<double>(env->action_space().action_size(), 0.0));
    env->reset(1);
    CHECK(env->variables().data() == vars);
    CHECK(env->observation().data() == obs);
  }
}

}  // namespace
}  // namespace rv::envs
