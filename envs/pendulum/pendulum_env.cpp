#include "envs/pendulum/pendulum_env.h"

#include <algorithm>
#include <cmath>

namespace rv::envs {

namespace {

const VariableDecl kVariables[] = {{"observation", 4}, {"action", 1}};
constexpr int kMaxSteps = 1000;
constexpr double kMaxAngle = 0.2;

}  // namespace

double expert_pendulum_reward(double pole_angle) {
  return std::fabs(pole_angle) <= kMaxAngle ? 1.0 : 0.0;
}

PendulumEnv::PendulumEnv(std::shared_ptr<const TaskSpec> spec)
    : MujocoEnv(std::move(spec), nullptr, Space::box(1, -3.0, 3.0), 4, 5) {
  check_schema(kVariables);
}

void PendulumEnv::do_reset(uint64_t seed) {
  Rng rng(seed);
  reset_data();
  mjData& d = data();
  for (int i = 0; i < model().nq; ++i) d.qpos[i] += rng.uniform(-0.01, 0.01);
  for (int i = 0; i < model().nv; ++i) d.qvel[i] += rng.uniform(-0.01, 0.01);
  mj_forward(&model(), &d);
  double zero = 0.0;
  fill({&zero, 1});
}

StepResult PendulumEnv::do_step(std::span<const double> action) {
  double a = std::clamp(action[0], -3.0, 3.0);
  simulate({&a, 1});
  fill({&a, 1});
  reward_ = expert_reward();
  StepResult r;
  bool finite = std::all_of(observation_.begin(), observation_.end(),
                            [](double v) { return std::isfinite(v); });
  r.terminated = !finite || std::fabs(observation_[1]) > kMaxAngle;
  r.truncated = !r.terminated && episode_step() >= kMaxSteps;
  return r;
}

void PendulumEnv::fill(std::span<const double> action) {
  const mjData& d = data();
  observation_ = {d.qpos[0], d.qpos[1], d.qvel[0], d.qvel[1]};
  std::copy(observation_.begin(), observation_.end(), variables_.begin());
  variables_[4] = action[0];
}

double PendulumEnv::expert_reward() const { return expert_pendulum_reward(variables_[1]); }

}  // namespace rv::envs
