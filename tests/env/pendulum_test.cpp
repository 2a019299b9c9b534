// The pendulum: model, observation, termination beyond 0.2 rad, the time
// limit, the reference reward and the fitness.
#include <doctest/doctest.h>

#include "envs/registry.h"
#include "envs/task/fitness_meter.h"

#include <algorithm>
#include <cmath>

#include "envs/pendulum/pendulum_env.h"

namespace rv::envs {
namespace {

TEST_CASE("pendulum model, spaces and observation") {
  PendulumEnv env(find_builtin("pendulum")->spec_pointer());
  CHECK(env.model().nq == 2);
  CHECK(env.model().nu == 1);
  CHECK(env.control_dt() == doctest::Approx(0.04));
  CHECK(env.action_space().describe() == "Box(-3, 3, 1)");
  env.reset(1);
  for (int i = 0; i < 2; ++i) CHECK(std::fabs(env.data().qpos[i]) <= 0.01);
  env.step(std::vector<double>{0.5});
  auto o = env.observation();
  CHECK(o[0] == env.data().qpos[0]);
  CHECK(o[1] == env.data().qpos[1]);
  CHECK(o[2] == env.data().qvel[0]);
  CHECK(o[3] == env.data().qvel[1]);
  CHECK(env.variables()[4] == 0.5);
  CHECK(env.reward() == 1.0);
  CHECK(expert_pendulum_reward(0.2) == 1.0);
  CHECK(expert_pendulum_reward(-0.21) == 0.0);
}

TEST_CASE("pushing one way tips the pole over; the fitness counts the upright steps") {
  PendulumEnv env(find_builtin("pendulum")->spec_pointer());
  env.reset(2);
  auto meter = std::make_unique<FitnessMeter>(find_builtin("pendulum")->spec(), find_builtin("pendulum")->programs());
  StepResult r;
  while (!r.done()) {
    r = env.step(std::vector<double>{3.0});
    meter->observe(env, r);
  }
  CHECK(r.terminated);
  CHECK(std::fabs(env.variables()[1]) > 0.2);
  CHECK(env.reward() == 0.0);
  int steps = env.episode_step();
  CHECK(steps < 50);
  CHECK(meter->episode_fitness() == doctest::Approx((steps - 1) / 1000.0));
}

TEST_CASE("a balancing controller lasts 1000 steps") {
  PendulumEnv env(find_builtin("pendulum")->spec_pointer());
  env.reset(3);
  auto meter = std::make_unique<FitnessMeter>(find_builtin("pendulum")->spec(), find_builtin("pendulum")->programs());
  StepResult r;
  while (!r.done()) {
    auto o = env.observation();
    // a hand-tuned linear controller on angle, angular velocity, position and velocity
    double u = 2.0 * o[1] + 0.3 * o[3] + 0.05 * o[0] + 0.1 * o[2];
    r = env.step(std::vector<double>{std::clamp(u, -3.0, 3.0)});
    meter->observe(env, r);
  }
  CHECK(r.truncated);
  CHECK(env.episode_step() == 1000);
  CHECK(meter->episode_fitness() == 1.0);
}

}  // namespace
}  // namespace rv::envs
