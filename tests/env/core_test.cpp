// The environment interface: spaces, action validation, the registry, and
// that every registered environment fills exactly its schema's variables.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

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

TEST_CASE("the registry lists every environment and rejects unknown names") {
  CHECK(env_names() == "driving, humanoid, door, loop, pendulum");
  for (const EnvEntry& e : env_registry()) {
    CAPTURE(e.name);
    CHECK(builtin_schemas().find(e.name));
    CHECK(!e.task.aspects.empty());
    CHECK(!e.task.fitness.empty());
    CHECK(e.task.max_episode_steps > 0);
    CHECK(e.expert_program.find("for " + std::string(e.name)) != std::string_view::npos);
  }
  try {
    make_env("nowhere");
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()) == "unknown environment `nowhere` (known: driving, humanoid, door, loop, pendulum)");
  }
}

TEST_CASE("every environment fills its schema's slots and validates actions") {
  for (const EnvEntry& e : env_registry()) {
    CAPTURE(e.name);
    std::unique_ptr<Env> env = e.make();
    CHECK(env->name() == e.name);
    CHECK(env->variable_count() == builtin_schemas().find(e.name)->slot_count);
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

}  // namespace
}  // namespace rv::envs
