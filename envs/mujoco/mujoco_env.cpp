#include "envs/mujoco/mujoco_env.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace rv::envs::mj {

MujocoEnv::MujocoEnv(std::shared_ptr<const TaskSpec> spec, ModelPtr own, Space action_space,
                     std::size_t observation_size, std::size_t variable_count)
    : Env(spec, std::move(action_space), observation_size, variable_count),
      owned_(std::move(own)),
      model_(owned_ ? owned_.get() : &shared_model(*spec)),
      data_(mj_makeData(model_)),
      frame_skip_(spec->mujoco.frame_skip) {
  if (!data_) throw std::runtime_error(fmt::format("{}: MuJoCo cannot allocate mjData", name()));
}

void MujocoEnv::reset_data() {
  mj_resetData(model_, data_.get());
}

void MujocoEnv::simulate(std::span<const double> ctrl) {
  std::copy(ctrl.begin(), ctrl.end(), data_->ctrl);
  for (int i = 0; i < frame_skip_; ++i) mj_step(model_, data_.get());
}

void MujocoEnv::apply_scene(std::span<const double> scene) {
  if (!scene.empty()) throw std::invalid_argument(fmt::format("{}: unexpected recorded scene", name()));
}

void MujocoEnv::restore_for_render(std::span<const double> scene, std::span<const double> state) {
  if (state.size() != static_cast<std::size_t>(model_->nq)) {
    throw std::invalid_argument(fmt::format("{}: recorded state has {} values, qpos has {}", name(),
                                            state.size(), model_->nq));
  }
  apply_scene(scene);
  std::copy(state.begin(), state.end(), data_->qpos);
  std::fill(data_->qvel, data_->qvel + model_->nv, 0.0);
  mj_forward(model_, data_.get());
}

}  // namespace rv::envs::mj
