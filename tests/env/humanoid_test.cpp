// The humanoid: the compiled model against humanoid-model-facts.txt, the
// 376-value observation layout, reset noise, the healthy range and
// termination, determinism, and the v4 and expert rewards.
#include <doctest/doctest.h>

#include "envs/registry.h"
#include "envs/task/fitness_meter.h"

#include <cmath>
#include <cstring>

#include "envs/humanoid/humanoid_env.h"

namespace rv::envs {
namespace {

std::vector<double> wiggle(int step) {
  std::vector<double> a(17);
  for (int i = 0; i < 17; ++i) a[i] = 0.4 * std::sin(0.3 * step + i);
  return a;
}

TEST_CASE("the humanoid model matches the fact table") {
  HumanoidEnv env(find_builtin("humanoid")->spec_pointer());
  const mjModel& m = env.model();
  CHECK(m.nq == 24);
  CHECK(m.nv == 23);
  CHECK(m.nu == 17);
  CHECK(m.nbody == 14);
  CHECK(m.njnt == 18);
  CHECK(m.ngeom == 18);
  CHECK(m.ntendon == 2);
  double mass = 0;
  for (int b = 0; b < m.nbody; ++b) mass += m.body_mass[b];
  CHECK(mass == doctest::Approx(42.116).epsilon(1e-5));
  CHECK(m.opt.timestep == 0.003);
  CHECK(m.opt.integrator == mjINT_RK4);
  CHECK(m.opt.solver == mjSOL_PGS);
  CHECK(m.opt.iterations == 50);
  CHECK(env.control_dt() == doctest::Approx(0.015));
  const char* motors[] = {"abdomen_y", "abdomen_z", "abdomen_x", "right_hip_x", "right_hip_z",
                          "right_hip_y", "right_knee", "left_hip_x", "left_hip_z", "left_hip_y",
                          "left_knee", "right_shoulder1", "right_shoulder2", "right_elbow",
                          "left_shoulder1", "left_shoulder2", "left_elbow"};
  const double gears[] = {100, 100, 100, 100, 100, 300, 200, 100, 100, 300, 200, 25, 25, 25, 25, 25, 25};
  for (int i = 0; i < 17; ++i) {
    CAPTURE(motors[i]);
    int joint = m.actuator_trnid[2 * i];
    CHECK(std::string(mj_id2name(&m, mjOBJ_JOINT, joint)) == motors[i]);
    CHECK(m.actuator_gear[6 * i] == gears[i]);
    CHECK(m.actuator_ctrlrange[2 * i] == -0.4);
    CHECK(m.actuator_ctrlrange[2 * i + 1] == 0.4);
  }
  // qpos order: the free joint, then abdomen z, y, x (not the actuator order)
  CHECK(m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, "abdomen_z")] == 7);
  CHECK(m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, "abdomen_y")] == 8);
  CHECK(m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, "abdomen_x")] == 9);
  CHECK(m.qpos0[2] == 1.4);
  int floor = mj_name2id(&m, mjOBJ_GEOM, "floor");
  CHECK(m.geom_condim[floor] == 3);
  CHECK(m.geom_friction[3 * floor + 1] == doctest::Approx(0.1));
  int knee = mj_name2id(&m, mjOBJ_JOINT, "left_knee");
  CHECK(m.jnt_stiffness[knee] == 1.0);  // only the left knee has stiffness, as in the reference
}

TEST_CASE("the observation: qpos[2:], qvel, cinert, cvel, qfrc_actuator, cfrc_ext") {
  HumanoidEnv env(find_builtin("humanoid")->spec_pointer());
  env.reset(11);
  for (int t = 0; t < 18; ++t) env.step(std::vector<double>(17, 0.0));  // lands on its feet at step 10
  env.step(wiggle(14));
  const mjModel& m = env.model();
  const mjData& d = env.data();
  auto o = env.observation();
  REQUIRE(o.size() == 376);
  for (int i = 0; i < 22; ++i) CHECK(o[i] == d.qpos[i + 2]);
  for (int i = 0; i < 23; ++i) CHECK(o[22 + i] == d.qvel[i]);
  for (int i = 0; i < 140; ++i) CHECK(o[45 + i] == d.cinert[i]);
  for (int i = 0; i < 84; ++i) CHECK(o[185 + i] == d.cvel[i]);
  for (int i = 0; i < 23; ++i) CHECK(o[269 + i] == d.qfrc_actuator[i]);
  for (int i = 0; i < 84; ++i) CHECK(o[292 + i] == d.cfrc_ext[i]);
  for (int i = 0; i < 10; ++i) CHECK(o[45 + i] == 0.0);  // the world body's rows are zero
  for (int i = 0; i < 6; ++i) CHECK(o[292 + i] == 0.0);
  // mj_rnePostConstraint ran: the bodies touching the floor carry contact forces
  CHECK(d.ncon > 0);
  double contact_force = 0;
  for (int i = 6; i < 84; ++i) contact_force += std::fabs(o[292 + i]);
  CHECK(contact_force > 1.0);
  CHECK(m.nbody == 14);
  // the variables: observation, the raw action, then x/y velocity and position
  auto v = env.variables();
  CHECK(v.size() == 397);
  std::vector<double> a = wiggle(14);
  for (int i = 0; i < 17; ++i) CHECK(v[376 + i] == a[i]);
  CHECK(v[395] == d.qpos[0]);
  CHECK(v[396] == d.qpos[1]);
}

TEST_CASE("reset: qpos0 plus U(-0.01, 0.01) on all 24, qvel U(-0.01, 0.01)") {
  HumanoidEnv env(find_builtin("humanoid")->spec_pointer());
  const mjModel& m = env.model();
  double spread = 0;
  for (uint64_t seed = 0; seed < 10; ++seed) {
    env.reset(seed);
    for (int i = 0; i < 24; ++i) {
      double dq = env.data().qpos[i] - m.qpos0[i];
      // qpos[3..6] is the root's quaternion, which mj_forward renormalises
      // after the noise: its components may move a little further.
      CHECK(std::fabs(dq) <= (i >= 3 && i < 7 ? 0.0105 : 0.01));
      spread = std::max(spread, std::fabs(dq));
    }
    for (int i = 0; i < 23; ++i) CHECK(std::fabs(env.data().qvel[i]) <= 0.01);
    CHECK(env.healthy());
    CHECK(env.reward() == 0.0);
  }
  CHECK(spread > 0.009);  // the noise is really there
}

TEST_CASE("same seed, same trajectory bit for bit") {
  HumanoidEnv a(find_builtin("humanoid")->spec_pointer()), b(find_builtin("humanoid")->spec_pointer());
  a.reset(5);
  b.reset(5);
  for (int t = 0; t < 15; ++t) {
    a.step(wiggle(t));
    b.step(wiggle(t));
  }
  CHECK(std::memcmp(a.variables().data(), b.variables().data(), 397 * sizeof(double)) == 0);
  b.reset(6);
  CHECK(std::memcmp(a.variables().data(), b.variables().data(), 397 * sizeof(double)) != 0);
}

TEST_CASE("healthy strictly inside (1, 2); falling terminates; the fitness is then 0") {
  HumanoidEnv env(find_builtin("humanoid")->spec_pointer());
  env.reset(3);
  auto meter = std::make_unique<FitnessMeter>(find_builtin("humanoid")->spec(), find_builtin("humanoid")->programs());
  std::vector<double> zero(17, 0.0);
  StepResult r;
  while (!r.done()) {
    r = env.step(zero);
    meter->observe(env, r);
  }
  CHECK(r.terminated);
  CHECK(env.episode_step() < 1000);
  CHECK(env.data().qpos[2] <= 1.0);
  CHECK(env.variables()[0] <= 1.0);  // torso_z
  CHECK(meter->episode_fitness() == 0.0);
  CHECK_THROWS_AS(env.step(zero), std::logic_error);
}

TEST_CASE("rewards: v4's reference and the paper's expert reward") {
  std::vector<double> a(17, 0.0);
  a[0] = 0.6, a[1] = 0.8;  // sum of squares 1
  CHECK(humanoid_v4_reward(2.0, a) == doctest::Approx(1.25 * 2 + 5 - 0.1));  // 7.4
  CHECK(expert_humanoid_reward(2.0, 1.4, a) == doctest::Approx(6.25 + 15 - 0.05));  // 21.2
  CHECK(expert_humanoid_reward(2.0, 2.0, a) == doctest::Approx(6.25 - 0.05));  // not healthy at 2.0
  CHECK(expert_humanoid_reward(2.0, 1.0, a) == doctest::Approx(6.25 - 0.05));
  HumanoidEnv env(find_builtin("humanoid")->spec_pointer());
  env.reset(2);
  double x0, y0;
  env.mass_centre(x0, y0);
  env.step(wiggle(0));
  double x1, y1;
  env.mass_centre(x1, y1);
  auto v = env.variables();
  CHECK(v[393] == doctest::Approx((x1 - x0) / 0.015));
  CHECK(env.reward() == humanoid_v4_reward(v[393], wiggle(0)));
  CHECK(env.expert_reward() == expert_humanoid_reward(v[393], v[0], wiggle(0)));
  // an action outside the box reaches the reward as it is; MuJoCo clamps the control
  std::vector<double> big(17, 1.0);
  env.step(big);
  CHECK(env.variables()[376] == 1.0);
  CHECK(env.data().ctrl[0] == 1.0);
  CHECK(env.data().actuator_force[0] == doctest::Approx(0.4));  // times gear 100 in qfrc_actuator
}

}  // namespace
}  // namespace rv::envs
