#include "envs/render/mujoco_renderer.h"

#include <GL/osmesa.h>
#include <fmt/format.h>

#include <cstring>
#include <stdexcept>

namespace rv::envs::render {

struct MujocoRenderer::Gl {
  OSMesaContext context = nullptr;
  std::vector<uint8_t> window;  // OSMesa's own colour buffer (MuJoCo draws offscreen)
  ~Gl() {
    if (context) OSMesaDestroyContext(context);
  }
};

namespace {

// The task's camera (render.camera in its task.toml): a camera of the
// model, or a free camera (following a body when it names one).
void set_camera(const mj::MujocoEnv& env, mjvCamera& cam, mjvOption& opt) {
  const mjModel& m = env.model();
  const CameraSpec& c = env.spec().render.camera;
  mjv_defaultCamera(&cam);
  mjv_defaultOption(&opt);
  if (!c.geom_groups.empty()) {
    for (int g = 0; g < mjNGROUP; ++g) opt.geomgroup[g] = 0;
    for (int g : c.geom_groups) opt.geomgroup[g] = 1;
  }
  if (!c.show_sites) {
    for (int g = 0; g < mjNGROUP; ++g) opt.sitegroup[g] = 0;
  }
  if (!c.name.empty()) {
    int id = mj_name2id(&m, mjOBJ_CAMERA, c.name.c_str());
    if (id < 0) throw std::invalid_argument(fmt::format("{}: the model has no camera `{}`", env.name(), c.name));
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid = id;
    return;
  }
  cam.type = mjCAMERA_FREE;
  if (!c.track_body.empty()) {
    int id = mj_name2id(&m, mjOBJ_BODY, c.track_body.c_str());
    if (id < 0) throw std::invalid_argument(fmt::format("{}: the model has no body `{}`", env.name(), c.track_body));
    cam.type = mjCAMERA_TRACKING;
    cam.trackbodyid = id;
  }
  cam.distance = c.distance;
  cam.azimuth = c.azimuth;
  cam.elevation = c.elevation;
}

}  // namespace

MujocoRenderer::MujocoRenderer(const mj::MujocoEnv& env, int width, int height)
    : gl_(std::make_unique<Gl>()), width_(width), height_(height) {
  gl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!gl_->context) throw std::runtime_error("cannot create an OSMesa context (is libosmesa6 installed?)");
  gl_->window.assign(static_cast<std::size_t>(width) * height * 4, 0);
  if (!OSMesaMakeCurrent(gl_->context, gl_->window.data(), GL_UNSIGNED_BYTE, width, height)) {
    throw std::runtime_error("cannot make the OSMesa context current");
  }
  mjModel sized = env.model();  // a shallow copy: only the visual settings change
  sized.vis.global.offwidth = width;
  sized.vis.global.offheight = height;
  sized.vis.quality.offsamples = 0;
  mjv_defaultScene(&scene_);
  mjv_makeScene(&env.model(), &scene_, 2000);
  scene_.flags[mjRND_SHADOW] = 0;
  scene_.flags[mjRND_REFLECTION] = 0;
  mjr_defaultContext(&context_);
  mjr_makeContext(&sized, &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) throw std::runtime_error("MuJoCo has no offscreen buffer");
  set_camera(env, camera_, option_);
  buffer_.resize(static_cast<std::size_t>(width) * height * 3);
}

MujocoRenderer::~MujocoRenderer() {
  OSMesaMakeCurrent(gl_->context, gl_->window.data(), GL_UNSIGNED_BYTE, width_, height_);
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void MujocoRenderer::render(const mj::MujocoEnv& env, Frame& out) {
  OSMesaMakeCurrent(gl_->context, gl_->window.data(), GL_UNSIGNED_BYTE, width_, height_);
  mjv_updateScene(&env.model(), &env.data(), &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &scene_, &context_);
  mjr_readPixels(buffer_.data(), nullptr, viewport, &context_);
  out.resize(width_, height_);
  std::size_t row = static_cast<std::size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {  // OpenGL rows run bottom to top
    std::memcpy(&out.rgb[y * row], &buffer_[(height_ - 1 - y) * row], row);
  }
}

}  // namespace rv::envs::render
