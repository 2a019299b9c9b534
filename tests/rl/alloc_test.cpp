// The training loop's per-step work allocates nothing: acting (Eigen),
// simulating, the reward program, the fitness meter and storing the
// transition. Learner updates (LibTorch) and episode ends (reset, the
// component statistics' checkpoint every few episodes, which grows its
// history) are outside this promise. Global operator new is replaced in
// this test binary to count allocations while a flag is set.
#include <doctest/doctest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "envs/task/fitness_meter.h"
#include "envs/registry.h"
#include "rl/agent.h"
#include "runtime/jit/compiled_reward.h"
#include "runtime/reward_evaluator.h"
#include "tests/rl/rl_test_support.h"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace rv::rl {
namespace {

// Steps `env_name` with the agent for `steps` steps (episodes restart),
// after a warm-up, and returns the allocations made by the steps
// themselves.
long allocations_while_stepping(const std::string& env_name, const std::string& program_file, int steps) {
  test::Program p = test::program_from_file(program_file);
  CompiledReward reward = compile_reward(p.checked());
  RewardEvaluator evaluator(reward);
  std::shared_ptr<const envs::Task> task = envs::load_task(env_name);
  std::unique_ptr<envs::Env> env = task->make_env();
  auto meter = std::make_unique<envs::FitnessMeter>(task->spec(), task->programs());
  TrainConfig c = env->action_space().kind == envs::SpaceKind::Box ? test::quick_sac(0) : test::quick_dqn(0);
  std::unique_ptr<Agent> agent = make_agent(env->action_space(), env->observation_size(), c.sac, c.dqn, 1);
  std::vector<float> obs(env->observation_size()), next(obs.size());
  std::vector<double> action(env->action_space().action_size());
  Rng rng(3);
  uint64_t episode = 0;
  auto to_float = [](std::span<const double> in, std::vector<float>& out) {
    for (std::size_t k = 0; k < in.size(); ++k) out[k] = static_cast<float>(in[k]);
  };
  env->reset(episode);
  to_float(env->observation(), obs);
  auto run = [&](int n) {
    for (int k = 0; k < n; ++k) {
      agent->act(obs, action, false, rng);
      envs::StepResult r = env->step(action);
      float total = static_cast<float>(evaluator.step(env->variables()));
      meter->observe(*env, r);
      to_float(env->observation(), next);
      agent->store(obs, action, total, next, r.terminated);
      obs.swap(next);
      if (r.done()) {
        bool was_counting = counting.exchange(false);
        evaluator.end_episode();
        meter->episode_fitness();
        env->reset(++episode);
        meter->begin_episode();
        to_float(env->observation(), obs);
        counting = was_counting;
      }
    }
  };
  run(200);  // warm-up: buffers reach their working sizes
  allocations = 0;
  counting = true;
  run(steps);
  counting = false;
  return allocations.load();
}

TEST_CASE("a training step allocates nothing outside the learner's updates (SAC, pendulum)") {
  CHECK(allocations_while_stepping("pendulum", "envs/pendulum/expert.rv", 2000) == 0);
}

TEST_CASE("a training step allocates nothing outside the learner's updates (DQN, loop)") {
  CHECK(allocations_while_stepping("loop", "envs/loop/expert.rv", 2000) == 0);
}

}  // namespace
}  // namespace rv::rl
