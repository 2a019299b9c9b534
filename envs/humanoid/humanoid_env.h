// The humanoid locomotion task, the equivalent of Gymnasium's Humanoid-v4:
// 17 motors (Box(-0.4, 0.4, 17)), frame skip 5 at 0.003 s (0.015 s per
// step), the 376-value observation (qpos without x and y, qvel, cinert, cvel,
// qfrc_actuator, cfrc_ext), healthy while the torso height is strictly inside
// (1, 2), terminated when unhealthy, truncated at 1000 steps. Its reference
// reward is v4's: 1.25 * vx + 5 - 0.1 * sum(action^2).
#pragma once

#include "envs/mujoco/mujoco_env.h"

namespace rv::envs {

inline constexpr std::size_t kHumanoidObservation = 376;

// Gymnasium v4's reward and the paper's expert reward (appendix C.2,
// envs/humanoid/expert.rv) from their inputs.
double humanoid_v4_reward(double x_velocity, std::span<const double> action);
double expert_humanoid_reward(double x_velocity, double torso_z, std::span<const double> action);

class HumanoidEnv final : public mj::MujocoEnv {
 public:
  explicit HumanoidEnv(std::shared_ptr<const TaskSpec> spec);
  double expert_reward() const override;
  bool healthy() const;
  // The mass-weighted centre of the bodies' centres of mass (xipos).
  void mass_centre(double& x, double& y) const;

 protected:
  void do_reset(uint64_t seed) override;
  StepResult do_step(std::span<const double> action) override;

 private:
  void fill_observation();
  void fill_variables(std::span<const double> action, double vx, double vy);
};

}  // namespace rv::envs
