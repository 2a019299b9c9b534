#include "envs/door/door_env.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace rv::envs {

namespace {

const VariableDecl kVariables[] = {{"observation", kDoorObservation},
                                   {"joint_velocities", 30},
                                   {"joint_forces", kDoorActions},
                                   {"action", kDoorActions}};
constexpr std::size_t kSlots = kDoorObservation + 30 + 2 * kDoorActions;
constexpr int kMaxSteps = 400;

int require_id(const mjModel& m, mjtObj type, const char* name) {
  int id = mj_name2id(&m, type, name);
  if (id < 0) throw std::logic_error(fmt::format("door model has no `{}`", name));
  return id;
}

}  // namespace

double expert_door_reward(std::span<const double, 3> d, double hinge,
                          std::span<const double> joint_velocities) {
  double distance = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  double velocity = 0.0;
  for (double v : joint_velocities) velocity += v * v;
  double bonus = (hinge > 0.2 ? 2.0 : 0.0) + (hinge > 1.0 ? 8.0 : 0.0) + (hinge > 1.35 ? 10.0 : 0.0);
  return 0.1 * distance - 0.1 * (hinge - 1.57) * (hinge - 1.57) - 1e-5 * velocity + bonus;
}

DoorEnv::DoorEnv(std::shared_ptr<const TaskSpec> spec)
    : MujocoEnv(spec, mj::copy_model(mj::shared_model(*spec)), Space::box(kDoorActions, -1.0, 1.0), kDoorObservation,
                kSlots),
      frame_pos_(3, 0.0),
      ctrl_(kDoorActions, 0.0) {
  check_schema(kVariables);
  const mjModel& m = model();
  frame_body_ = require_id(m, mjOBJ_BODY, "frame");
  grasp_site_ = require_id(m, mjOBJ_SITE, "S_grasp");
  handle_site_ = require_id(m, mjOBJ_SITE, "S_handle");
  hinge_ = m.jnt_qposadr[require_id(m, mjOBJ_JOINT, "door_hinge")];
  latch_ = m.jnt_qposadr[require_id(m, mjOBJ_JOINT, "latch")];
  if (m.nu != kDoorActions || m.nq != 30 || m.nv != 30) throw std::logic_error("door model sizes");
  std::copy(m.body_pos + 3 * frame_body_, m.body_pos + 3 * frame_body_ + 3, frame_pos_.begin());
}

void DoorEnv::set_frame(const double pos[3]) {
  std::copy(pos, pos + 3, mutable_model().body_pos + 3 * frame_body_);
  std::copy(pos, pos + 3, frame_pos_.begin());
}

void DoorEnv::apply_scene(std::span<const double> scene) {
  if (scene.size() != 3) throw std::invalid_argument("door: the recorded scene is the frame position (3 values)");
  set_frame(scene.data());
}

void DoorEnv::do_reset(uint64_t seed) {
  Rng rng(seed);
  double pos[3];
  pos[0] = rng.uniform(-0.3, -0.2);
  pos[1] = rng.uniform(0.25, 0.35);
  pos[2] = rng.uniform(0.252, 0.35);
  set_frame(pos);
  reset_data();
  mj_forward(&model(), &data());
  std::fill(ctrl_.begin(), ctrl_.end(), 0.0);
  fill(ctrl_);
}

StepResult DoorEnv::do_step(std::span<const double> action) {
  const mjModel& m = model();
  std::array<double, kDoorActions> a;
  for (int i = 0; i < kDoorActions; ++i) {
    a[i] = std::clamp(action[i], -1.0, 1.0);
    double lo = m.actuator_ctrlrange[2 * i], hi = m.actuator_ctrlrange[2 * i + 1];
    ctrl_[i] = 0.5 * (lo + hi) + a[i] * 0.5 * (hi - lo);
  }
  simulate(ctrl_);
  fill(a);
  reward_ = expert_reward();
  StepResult r;
  r.terminated = hinge_angle() >= kDoorSuccessAngle;
  r.truncated = !r.terminated && episode_step() >= kMaxSteps;
  return r;
}

void DoorEnv::fill(std::span<const double> action) {
  const mjData& d = data();
  double* o = observation_.data();
  o = std::copy(d.qpos + 1, d.qpos + 28, o);
  *o++ = d.qpos[latch_];
  *o++ = d.qpos[hinge_];
  const double* palm = d.site_xpos + 3 * grasp_site_;
  const double* handle = d.site_xpos + 3 * handle_site_;
  o = std::copy(palm, palm + 3, o);
  o = std::copy(handle, handle + 3, o);
  for (int i = 0; i < 3; ++i) *o++ = palm[i] - handle[i];
  *o++ = d.qpos[hinge_] > 1.0 ? 1.0 : -1.0;
  double* v = std::copy(observation_.begin(), observation_.end(), variables_.data());
  v = std::copy(d.qvel, d.qvel + 30, v);
  v = std::copy(d.actuator_force, d.actuator_force + kDoorActions, v);
  std::copy(action.begin(), action.end(), v);
}

double DoorEnv::expert_reward() const {
  std::span<const double, 3> d(variables_.data() + 35, 3);
  return expert_door_reward(d, variables_[28], std::span<const double>(variables_).subspan(39, 30));
}

}  // namespace rv::envs
