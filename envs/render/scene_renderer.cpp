#include "envs/render/scene_renderer.h"

#include <fmt/format.h>

#include <stdexcept>

#include "envs/render/mujoco_renderer.h"

namespace rv::envs::render {

namespace {

class MujocoScene final : public SceneRenderer {
 public:
  MujocoScene(const mj::MujocoEnv& env, int w, int h) : renderer_(env, w, h) {}
  void draw(const Env& env, int, Frame& out) override {
    renderer_.render(static_cast<const mj::MujocoEnv&>(env), out);
  }

 private:
  MujocoRenderer renderer_;
};

}  // namespace

std::unique_ptr<SceneRenderer> SceneRenderer::make(const Env& env, int width, int height) {
  const std::string& kind = env.spec().render.kind;
  if (kind == "mujoco") {
    const auto* m = dynamic_cast<const mj::MujocoEnv*>(&env);
    if (!m) throw std::invalid_argument(fmt::format("{}: render.kind is mujoco, but its simulator is not", env.name()));
    return std::make_unique<MujocoScene>(*m, width, height);
  }
  static const std::vector<RendererCode> codes = builtin_renderer_codes();
  for (const RendererCode& c : codes) {
    if (c.kind == kind) return c.make(env, width, height);
  }
  if (kind == "none") throw std::invalid_argument(fmt::format("{} is not drawn (render.kind = \"none\")", env.name()));
  throw std::invalid_argument(fmt::format("{}: no renderer of kind `{}`", env.name(), kind));
}

}  // namespace rv::envs::render
