#include "envs/humanoid/humanoid_env.h"

#include <algorithm>
#include <cmath>

#include "compiler/support/random.h"

namespace rv::envs {

namespace {

constexpr int kActions = 17;
const VariableDecl kVariables[] = {{"observation", kHumanoidObservation}, {"action", kActions},
                                   {"x_velocity", 1},  {"y_velocity", 1},
                                   {"x_position", 1},  {"y_position", 1}};
constexpr std::size_t kSlots = kHumanoidObservation + kActions + 4;
constexpr std::size_t kVx = kHumanoidObservation + kActions;
constexpr int kMaxSteps = 1000;
constexpr double kResetNoise = 0.01;

double sum_squares(std::span<const double> a) {
  double s = 0.0;
  for (double x : a) s += x * x;
  return s;
}

}  // namespace

double humanoid_v4_reward(double x_velocity, std::span<const double> action) {
  return 1.25 * x_velocity + 5.0 - 0.1 * sum_squares(action);
}

double expert_humanoid_reward(double x_velocity, double torso_z, std::span<const double> action) {
  const double w_fwd = 1.25, w_ctrl = 0.1;
  double healthy = (1.0 < torso_z && torso_z < 2.0) ? 15.0 : 0.0;
  return 2.5 * w_fwd * x_velocity + healthy - 0.5 * w_ctrl * sum_squares(action);
}

HumanoidEnv::HumanoidEnv(std::shared_ptr<const TaskSpec> spec)
    : MujocoEnv(std::move(spec), nullptr, Space::box(kActions, -0.4, 0.4), kHumanoidObservation, kSlots) {
  check_schema(kVariables);
}

bool HumanoidEnv::healthy() const {
  double z = data().qpos[2];
  return 1.0 < z && z < 2.0;
}

void HumanoidEnv::mass_centre(double& x, double& y) const {
  const mjModel& m = model();
  const mjData& d = data();
  double total = 0.0;
  x = y = 0.0;
  for (int b = 0; b < m.nbody; ++b) {
    x += m.body_mass[b] * d.xipos[3 * b];
    y += m.body_mass[b] * d.xipos[3 * b + 1];
    total += m.body_mass[b];
  }
  x /= total, y /= total;
}

void HumanoidEnv::do_reset(uint64_t seed) {
  Rng rng(seed);
  reset_data();
  const mjModel& m = model();
  mjData& d = data();
  for (int i = 0; i < m.nq; ++i) d.qpos[i] = m.qpos0[i] + rng.uniform(-kResetNoise, kResetNoise);
  for (int i = 0; i < m.nv; ++i) d.qvel[i] = rng.uniform(-kResetNoise, kResetNoise);
  mj_forward(&m, &d);
  fill_observation();
  std::vector<double> zero(kActions, 0.0);
  fill_variables(zero, 0.0, 0.0);
}

StepResult HumanoidEnv::do_step(std::span<const double> action) {
  double x0, y0, x1, y1;
  mass_centre(x0, y0);
  simulate(action);  // MuJoCo clamps ctrl to ctrlrange; the reward sees the raw action
  mj_rnePostConstraint(&model(), &data());  // else cfrc_ext stays zero
  mass_centre(x1, y1);
  double vx = (x1 - x0) / control_dt(), vy = (y1 - y0) / control_dt();
  fill_observation();
  fill_variables(action, vx, vy);
  reward_ = humanoid_v4_reward(vx, action);
  StepResult r;
  r.terminated = !healthy();
  r.truncated = !r.terminated && episode_step() >= kMaxSteps;
  return r;
}

void HumanoidEnv::fill_observation() {
  const mjModel& m = model();
  const mjData& d = data();
  double* o = observation_.data();
  auto put = [&o](const double* src, int n) { o = std::copy(src, src + n, o); };
  put(d.qpos + 2, m.nq - 2);
  put(d.qvel, m.nv);
  put(d.cinert, 10 * m.nbody);
  put(d.cvel, 6 * m.nbody);
  put(d.qfrc_actuator, m.nv);
  put(d.cfrc_ext, 6 * m.nbody);
}

void HumanoidEnv::fill_variables(std::span<const double> action, double vx, double vy) {
  std::copy(observation_.begin(), observation_.end(), variables_.begin());
  std::copy(action.begin(), action.end(), variables_.begin() + kHumanoidObservation);
  variables_[kVx] = vx;
  variables_[kVx + 1] = vy;
  variables_[kVx + 2] = data().qpos[0];
  variables_[kVx + 3] = data().qpos[1];
}

double HumanoidEnv::expert_reward() const {
  std::span<const double> v = variables_;
  return expert_humanoid_reward(v[kVx], v[0], v.subspan(kHumanoidObservation, kActions));
}

}  // namespace rv::envs
