// The paper's fitness functions (appendix B.2, Eq. 2-4) as the built-in
// tasks define them in their task folders (a per-step value in the reward
// language, aggregated as task.toml says), on hand-built states, with the
// expected values worked out by hand in the comments.
#include <doctest/doctest.h>

#include <cmath>
#include <deque>
#include <vector>

#include "envs/registry.h"
#include "envs/task/fitness_meter.h"

namespace rv::envs {
namespace {

// A stand-in simulator of a built-in task whose steps set the variables to
// scripted values (name -> value; the rest 0).
class ScriptedEnv final : public Env {
 public:
  explicit ScriptedEnv(const std::string& task)
      : Env(find_builtin(task)->spec_pointer(), stated_action_space(find_builtin(task)->spec()), 1,
            find_builtin(task)->spec().schema->slot_count) {}
  void then(std::vector<std::pair<std::string, double>> values, StepResult end = {}) {
    script_.push_back({std::move(values), end});
  }
  double expert_reward() const override { return 0; }
  double step_seconds() const override { return 0.1; }
  std::span<const double> scene() const override { return {}; }
  std::span<const double> state() const override { return {}; }
  void restore_for_render(std::span<const double>, std::span<const double>) override {}

 protected:
  void do_reset(uint64_t) override { std::fill(variables_.begin(), variables_.end(), 0.0); }
  StepResult do_step(std::span<const double>) override {
    auto [values, end] = script_.front();
    script_.pop_front();
    std::fill(variables_.begin(), variables_.end(), 0.0);
    for (const auto& [name, v] : values) variables_[spec().schema->find(name)->slot] = v;
    return end;
  }

 private:
  std::deque<std::pair<std::vector<std::pair<std::string, double>>, StepResult>> script_;
};

// The fitness of one scripted episode of `task`.
double fitness(ScriptedEnv& env) {
  const Task& t = *find_builtin(env.name());
  FitnessMeter meter(t.spec(), t.programs());
  env.reset(0);
  std::vector<double> action(env.action_space().action_size(), 0.0);
  while (!env.episode_over()) meter.observe(env, env.step(action));
  return meter.episode_fitness();
}

// Eq. 2 on one step (the episode's mean is that step's value).
double driving_step(bool collision, double speed, double min_pos) {
  ScriptedEnv env("driving");
  env.then({{"collision", collision ? 1.0 : 0.0}, {"speed", speed}, {"min_pos", min_pos}}, {false, true});
  return fitness(env);
}

TEST_CASE("Eq. 2: driving step fitness (envs/driving/fitness.rv)") {
  CHECK(driving_step(true, 10.0, 0.0) == -1.0);   // collision first
  CHECK(driving_step(false, 2.4, 0.0) == 0.0);    // below v_min_limit 2.5
  CHECK(driving_step(false, 15.1, 0.0) == 0.0);   // above v_max_limit 15
  CHECK(driving_step(false, 10.0, 4.1) == 0.0);   // beyond d_fail 4
  CHECK(driving_step(false, 10.0, 0.3) == 1.0);   // inside both ranges
  CHECK(driving_step(false, 8.0, 0.5) == 1.0);    // range edges are inside
  CHECK(driving_step(false, 11.5, 0.5) == 1.0);
  // 7 m/s: 1 m under 8, speed score 1 - 1/3.5 = 0.7142857; distance score 1
  CHECK(driving_step(false, 7.0, 0.3) == doctest::Approx((1 - 1 / 3.5 + 1) / 2));
  // 12.5 m/s and 0.75 m: (0.7142857 + (1 - 0.25/0.5)) / 2 = 0.6071429
  CHECK(driving_step(false, 12.5, 0.75) == doctest::Approx(0.6071428571));
  // 1.2 m from the waypoint: distance score 0, speed score 1
  CHECK(driving_step(false, 10.0, 1.2) == 0.5);
  // 4 m/s: 4 under 8, speed score max(0, 1 - 4/3.5) = 0
  CHECK(driving_step(false, 4.0, 0.0) == 0.5);
  // the mean over steps: (1 + 0.5) / 2
  ScriptedEnv two("loop");
  two.then({{"speed", 10.0}, {"min_pos", 0.3}});
  two.then({{"speed", 10.0}, {"min_pos", 1.2}}, {false, true});
  CHECK(fitness(two) == 0.75);
}

TEST_CASE("Eq. 3: humanoid fitness, the mean velocity if upright for all steps") {
  ScriptedEnv lasted("humanoid");
  lasted.then({{"x_velocity", 1.0}});
  lasted.then({{"x_velocity", 2.0}});
  lasted.then({{"x_velocity", 3.0}}, {false, true});  // truncated: the episode lasted
  CHECK(fitness(lasted) == 2.0);
  ScriptedEnv fell("humanoid");
  fell.then({{"x_velocity", 4.0}});
  fell.then({{"x_velocity", 4.0}}, {true, false});  // terminated: fell
  CHECK(fitness(fell) == 0.0);
}

double door_after(int steps) {
  ScriptedEnv env("door");
  for (int k = 1; k < steps; ++k) env.then({{"door_hinge_angle", 0.5}});
  env.then({{"door_hinge_angle", 1.4}}, {true, false});  // success ends the episode
  return fitness(env);
}

TEST_CASE("Eq. 4: door fitness, by the steps the opening took") {
  CHECK(door_after(50) == doctest::Approx(1.0));    // -50/700 + 75/70 = 70/70
  CHECK(door_after(400) == doctest::Approx(0.5));   // (-40 + 75) / 70
  CHECK(door_after(225) == doctest::Approx(0.75));  // (-22.5 + 75) / 70
  CHECK(door_after(10) == doctest::Approx(1.0));    // under T_min counts as 50
  ScriptedEnv never("door");
  for (int k = 1; k < 400; ++k) never.then({{"door_hinge_angle", 1.0}});
  never.then({{"door_hinge_angle", 1.0}}, {false, true});
  CHECK(fitness(never) == 0.0);
}

TEST_CASE("the pendulum: the share of the 1000 steps before the pole fell") {
  ScriptedEnv env("pendulum");
  for (int k = 0; k < 299; ++k) env.then({});
  env.then({}, {true, false});
  CHECK(fitness(env) == 299.0 / 1000.0);
}

TEST_CASE("the mean over episodes") {
  std::vector<double> s{0.5, 1.0, 0.0};
  CHECK(mean_fitness(s) == 0.5);
  CHECK(mean_fitness({}) == 0.0);
}

// A task whose success is its fitness program's own `success = c` output
// (no episode.success_when): an episode that ends with the fingertip farther
// than 10 cm from the target scores `otherwise`, -1.
TEST_CASE("fitness: a fitness program's success output decides only_on_success") {
  const std::string folder = std::string(REVOLVEC_SOURCE_DIR) + "/tests/data/tasks/reacher_success";
  std::shared_ptr<const Task> task = load_task(folder);
  std::unique_ptr<Env> env = make_env(folder);
  FitnessMeter meter(task->spec(), task->programs());
  const Schema& schema = *task->spec().schema;
  uint32_t tip = schema.find("fingertip")->slot, goal = schema.find("target")->slot;
  int successes = 0, failures = 0;
  for (uint64_t seed = 0; seed < 12; ++seed) {
    env->reset(seed);
    meter.begin_episode();
    std::vector<double> action(env->action_space().action_size(), 0.0);
    while (!env->episode_over()) meter.observe(*env, env->step(action));
    std::span<const double> v = env->variables();
    double d = std::hypot(v[tip] - v[goal], v[tip + 1] - v[goal + 1]);
    CAPTURE(seed);
    CHECK(meter.success() == (d < 0.1));
    if (meter.success()) {
      ++successes;
      CHECK(meter.episode_fitness() >= 0.0);
    } else {
      ++failures;
      CHECK(meter.episode_fitness() == -1.0);
    }
  }
  CHECK(successes > 0);  // both outcomes occur, so both branches are tested
  CHECK(failures > 0);
}

}  // namespace
}  // namespace rv::envs
