// The generic MuJoCo task: a user's MJCF model and task.toml, and no C++.
// Actions become ctrl as mujoco.action_to_ctrl says (clipped to the box
// first unless clip_actions is false), each step runs frame_skip physics
// steps, the variables are filled from the model by name
// (mjcf_sources.h), the episode terminates when episode.terminate_when
// holds or a variable is not finite, and is truncated at
// episode.max_steps. The environment's own reward is env_reward.rv (or the
// expert reward). A reset starts from the model's qpos0 (or a keyframe) with
// uniform noise of qpos_noise and qvel_noise, drawn from the seed.
#pragma once

#include <memory>
#include <vector>

#include "compiler/diagnostics/diagnostic.h"
#include "envs/mujoco/mjcf_sources.h"
#include "envs/mujoco/mujoco_env.h"
#include "envs/task/task_programs.h"

namespace rv::envs {

// What a task folder asks of the model, checked: MuJoCo accepts it (RV5008,
// MuJoCo's message), every variable's sources name what the model has
// (RV5006) and add up to the schema's width (RV5009), the actions fit the
// actuators (RV5007), the observation and the keyframe exist (RV5006), and
// the control step is the one task.toml states (RV5005).
bool check_mjcf_task(const TaskSpec& spec, Diagnostics& diags);

std::unique_ptr<Env> make_mjcf_env(std::shared_ptr<const TaskSpec> spec, const TaskPrograms& programs);

class MjcfEnv final : public mj::MujocoEnv {
 public:
  MjcfEnv(std::shared_ptr<const TaskSpec> spec, const TaskPrograms& programs);
  double expert_reward() const override;

 protected:
  void do_reset(uint64_t seed) override;
  StepResult do_step(std::span<const double> action) override;

 private:
  void fill(std::span<const double> action, const double mass_centre_velocity[3]);
  bool terminated();

  mj::VariableFiller filler_;
  std::shared_ptr<CompiledReward> terminate_, env_reward_, expert_;
  std::vector<std::pair<std::size_t, std::size_t>> observation_ranges_;  // slot, count
  std::vector<double> applied_, ctrl_, slots_, out_;
};

}  // namespace rv::envs
