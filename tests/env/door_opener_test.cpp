// The door's scripted opener (envs/door/door_opener.h), through the task's
// "scripted" baseline policy: from the frame positions of several resets it
// turns the latch and opens the door within the episode; one policy serves
// episode after episode, and the same seed gives the same actions.
#include <doctest/doctest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "envs/baseline_policy.h"
#include "envs/door/door_env.h"
#include "envs/registry.h"

namespace rv::envs {
namespace {

struct Episode {
  int steps = 0;
  bool opened = false;       // ended by success
  double latch_turned = 0;   // the largest latch angle
  std::vector<double> actions;
};

Episode run(Env& env, const Policy& policy, uint64_t seed) {
  const auto& door = dynamic_cast<const DoorEnv&>(env);
  env.reset(seed);
  Episode e;
  while (!env.episode_over()) {
    std::vector<double> a = policy(env.observation());
    e.actions.insert(e.actions.end(), a.begin(), a.end());
    StepResult r = env.step(a);
    ++e.steps;
    e.latch_turned = std::max(e.latch_turned, door.latch_angle());
    if (r.terminated) e.opened = door.hinge_angle() >= kDoorSuccessAngle;
  }
  return e;
}

TEST_CASE("the scripted opener opens the door from every frame position tried") {
  const Task& task = *find_builtin("door");
  REQUIRE(task.has_scripted_policy());
  std::unique_ptr<Env> env = task.make_env();
  std::vector<int> steps;
  for (uint64_t seed = 0; seed < 8; ++seed) {
    CAPTURE(seed);
    Policy policy = make_baseline_policy("scripted", *env, seed);
    Episode e = run(*env, policy, seed);
    CHECK(e.opened);
    CHECK(e.steps <= 400);
    CHECK(e.latch_turned > 1.2);  // the bolt was freed by the latch, not forced past the post
    steps.push_back(e.steps);
  }
  std::sort(steps.begin(), steps.end());
  MESSAGE("steps to open, 8 seeds: median " << steps[4] << ", range " << steps.front() << "-" << steps.back());
  // docs/environments.md: 127-150 steps over 3000 seeds, 131 at the centre of the frame's box
  CHECK(steps.back() < 250);
}

TEST_CASE("the scripted opener restarts on each reset and is deterministic") {
  std::unique_ptr<Env> env = make_env("door"), other = make_env("door");
  Policy reused = make_baseline_policy("scripted", *env, 0);
  Episode first = run(*env, reused, 21), second = run(*env, reused, 22);
  CHECK(first.opened);
  CHECK(second.opened);  // the same policy again, after a reset
  Episode again = run(*other, make_baseline_policy("scripted", *other, 0), 22);
  CHECK(again.steps == second.steps);
  CHECK(again.actions == second.actions);
  CHECK(std::all_of(second.actions.begin(), second.actions.end(), [](double a) { return a >= -1.0 && a <= 1.0; }));
}

}  // namespace
}  // namespace rv::envs
