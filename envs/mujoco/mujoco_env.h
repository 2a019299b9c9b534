// The part the MuJoCo tasks share: a model (shared or private), one mjData
// per instance, frame skipping, and drawing support (the render state is
// qpos; restoring it recomputes the kinematics).
#pragma once

#include "envs/core/env.h"
#include "envs/mujoco/model.h"

namespace rv::envs::mj {

class MujocoEnv : public Env {
 public:
  const mjModel& model() const { return *model_; }
  mjData& data() const { return *data_; }
  int frame_skip() const { return frame_skip_; }
  // Seconds of simulated time per control step.
  double control_dt() const { return model_->opt.timestep * frame_skip_; }
  double step_seconds() const override { return control_dt(); }

  std::span<const double> state() const override {
    return {data_->qpos, static_cast<std::size_t>(model_->nq)};
  }
  std::span<const double> scene() const override { return {}; }
  void restore_for_render(std::span<const double> scene, std::span<const double> state) override;

 protected:
  // `own` is a private copy of the model (or null to use the task's shared
  // one); the frame skip is the spec's mujoco.frame_skip.
  MujocoEnv(std::shared_ptr<const TaskSpec> spec, ModelPtr own, Space action_space, std::size_t observation_size,
            std::size_t variable_count);

  // ctrl = `ctrl`, then frame_skip mj_step calls.
  void simulate(std::span<const double> ctrl);
  // Puts the model's reference pose back: qpos = qpos0, qvel = 0, no actuation.
  void reset_data();
  mjModel& mutable_model() { return *owned_; }
  // Applies a recorded scene (door: the frame position) before drawing.
  virtual void apply_scene(std::span<const double> scene);

 private:
  ModelPtr owned_;
  const mjModel* model_;
  DataPtr data_;
  int frame_skip_;
};

}  // namespace rv::envs::mj
