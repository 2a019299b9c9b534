// The dexterous door-opening task, the equivalent of the Adroit door: a
// 24-joint hand on a 4-joint arm (28 position servos, action Box(-1, 1, 28)
// scaled to each servo's control range), 0.002 s Euler steps with frame skip
// 5. Each episode moves the door frame to a random place; the hand must turn
// the latch to free the bolt, then pull the door open. 400 steps; success
// (hinge angle >= 1.35 rad) ends the episode early.
#pragma once

#include "compiler/support/random.h"
#include "envs/mujoco/mujoco_env.h"

namespace rv::envs {

inline constexpr std::size_t kDoorObservation = 39;
inline constexpr int kDoorActions = 28;
inline constexpr double kDoorSuccessAngle = 1.35;

// The dense reward of appendix C.3 (envs/door/expert.rv), reproduced as the
// paper prints it: +0.1 times the palm-to-handle distance (which looks like
// the reference environment's sign bug), -0.1 (hinge - 1.57)^2,
// -1e-5 sum(qvel^2), and bonuses +2 past 0.2 rad, +8 past 1.0, +10 past 1.35.
double expert_door_reward(std::span<const double, 3> palm_to_handle, double hinge,
                          std::span<const double> joint_velocities);

class DoorEnv final : public mj::MujocoEnv {
 public:
  explicit DoorEnv(std::shared_ptr<const TaskSpec> spec);
  double expert_reward() const override;
  std::span<const double> scene() const override { return frame_pos_; }
  double hinge_angle() const { return data().qpos[hinge_]; }
  double latch_angle() const { return data().qpos[latch_]; }

 protected:
  void do_reset(uint64_t seed) override;
  StepResult do_step(std::span<const double> action) override;
  void apply_scene(std::span<const double> scene) override;

 private:
  void set_frame(const double pos[3]);
  void fill(std::span<const double> action);

  int frame_body_, grasp_site_, handle_site_, hinge_, latch_;
  std::vector<double> frame_pos_;
  std::vector<double> ctrl_;
};

}  // namespace rv::envs
