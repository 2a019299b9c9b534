// Offscreen pictures of the MuJoCo tasks without a display: an OSMesa
// context on Mesa's software renderer (llvmpipe), MuJoCo's offscreen buffer
// sized to the frame, no multisampling, shadows or reflections (10x faster
// on a CPU). The camera is the task's (render.camera in its task.toml: a
// camera of the model, or a free camera that may follow a body).
#pragma once

#include <mujoco/mujoco.h>

#include <memory>

#include "envs/mujoco/mujoco_env.h"
#include "envs/render/frame.h"

namespace rv::envs::render {

class MujocoRenderer {
 public:
  // Creates the GL context and MuJoCo's render context (about 0.5 s).
  // Throws std::runtime_error when no context can be made.
  MujocoRenderer(const mj::MujocoEnv& env, int width, int height);
  ~MujocoRenderer();
  MujocoRenderer(const MujocoRenderer&) = delete;
  MujocoRenderer& operator=(const MujocoRenderer&) = delete;

  // Draws the environment's current mjData.
  void render(const mj::MujocoEnv& env, Frame& out);

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
  int width_, height_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  std::vector<uint8_t> buffer_;
};

}  // namespace rv::envs::render
