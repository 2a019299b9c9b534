// Drawing a task's state, for videos and pictures. How a task is drawn is
// its task.toml's render.kind: "mujoco" (the generic offscreen MuJoCo
// renderer, with the task's camera), "none", or a renderer a task folder
// brings (the driving tasks' "driving"), reached through a list generated
// from the task list in envs/CMakeLists.txt, so nothing here knows a task.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "envs/core/env.h"
#include "envs/render/frame.h"

namespace rv::envs::render {

class SceneRenderer {
 public:
  virtual ~SceneRenderer() = default;
  // Draws the environment's current (restored) state.
  virtual void draw(const Env& env, int step, Frame& out) = 0;
  // The renderer `env`'s task asks for; throws std::invalid_argument for a
  // task that is not drawn (render.kind = "none") or an unknown kind.
  static std::unique_ptr<SceneRenderer> make(const Env& env, int width, int height);
};

}  // namespace rv::envs::render

namespace rv::envs {

// A task folder's own renderer (envs/<task>/task.cmake: renderer_codes).
struct RendererCode {
  std::string kind;  // render.kind in task.toml
  std::function<std::unique_ptr<render::SceneRenderer>(const Env& env, int width, int height)> make;
};

std::vector<RendererCode> builtin_renderer_codes();  // generated

}  // namespace rv::envs
