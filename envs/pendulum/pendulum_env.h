// The pendulum task: balance a hinged pole on a cart (the inverted-pendulum
// benchmark). Action Box(-3, 3, 1), observation (cart position, pole angle,
// and their velocities), frame skip 2 at 0.02 s (0.04 s per step). Ends when
// the pole leans beyond 0.2 rad or after 1000 steps. Small and fast: the
// continuous task for tests, demos and the quick evolution preset.
#pragma once

#include "compiler/support/random.h"
#include "envs/mujoco/mujoco_env.h"

namespace rv::envs {

// The expert reward (envs/pendulum/expert.rv): 1 while |angle| <= 0.2.
double expert_pendulum_reward(double pole_angle);

class PendulumEnv final : public mj::MujocoEnv {
 public:
  explicit PendulumEnv(std::shared_ptr<const TaskSpec> spec);
  double expert_reward() const override;

 protected:
  void do_reset(uint64_t seed) override;
  StepResult do_step(std::span<const double> action) override;

 private:
  void fill(std::span<const double> action);
};

}  // namespace rv::envs
