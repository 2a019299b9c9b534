// The door: the compiled model against door-model-facts.txt (counts, masses,
// options, actuators, tendons, pairs, every site and body position at
// qpos = 0), the latch blocking the bolt, the observation layout, action
// scaling, reset ranges, determinism, success and time limit, the reward.
#include <doctest/doctest.h>

#include "envs/registry.h"
#include "envs/task/fitness_meter.h"

#include <cmath>
#include <cstring>
#include <string>

#include "envs/door/door_env.h"

namespace rv::envs {
namespace {

#include "door_facts.inc"

struct Forward {
  const mjModel& m;
  mj::DataPtr d;
  explicit Forward(const mjModel& model) : m(model), d(mj_makeData(&model)) { mj_forward(&m, d.get()); }
};

TEST_CASE("door model: counts, options and masses of the fact table") {
  const mjModel& m = mj::shared_model(find_builtin("door")->spec());
  CHECK(m.nq == 30);
  CHECK(m.nv == 30);
  CHECK(m.nu == 28);
  CHECK(m.na == 0);
  CHECK(m.nbody == 31);
  CHECK(m.njnt == 30);
  CHECK(m.ngeom == 37);
  CHECK(m.nsite == 29);
  CHECK(m.ntendon == 44);
  CHECK(m.nwrap == 56);
  CHECK(m.npair == 19);
  CHECK(m.nexclude == 0);
  CHECK(m.neq == 0);
  CHECK(m.nsensor == 65);
  CHECK(m.ncam == 2);
  CHECK(m.nlight == 1);
  CHECK(m.nmocap == 1);
  CHECK(m.nmat == 14);
  CHECK(m.ntex == 2);
  CHECK(m.opt.timestep == 0.002);
  CHECK(m.opt.integrator == mjINT_EULER);
  CHECK(m.opt.solver == mjSOL_NEWTON);
  CHECK(m.opt.iterations == 20);
  CHECK(m.opt.noslip_iterations == 20);
  double mass = 0;
  for (int b = 0; b < m.nbody; ++b) mass += m.body_mass[b];
  CHECK(mass == doctest::Approx(79.407153).epsilon(1e-8));
  CHECK(m.body_mass[mj_name2id(&m, mjOBJ_BODY, "table")] == doctest::Approx(60.606193).epsilon(1e-8));
  auto subtree = [&](const char* name) { return m.body_subtreemass[mj_name2id(&m, mjOBJ_BODY, name)]; };
  CHECK(subtree("forearm") == doctest::Approx(4.911));
  CHECK(subtree("frame") == doctest::Approx(13.82596).epsilon(1e-6));
  CHECK(subtree("latch") == doctest::Approx(3.53743));
  const char* joints[] = {"ARTz", "ARRx", "ARRy", "ARRz", "WRJ1", "WRJ0", "FFJ3", "FFJ2", "FFJ1", "FFJ0",
                          "MFJ3", "MFJ2", "MFJ1", "MFJ0", "RFJ3", "RFJ2", "RFJ1", "RFJ0", "LFJ4", "LFJ3",
                          "LFJ2", "LFJ1", "LFJ0", "THJ4", "THJ3", "THJ2", "THJ1", "THJ0", "door_hinge", "latch"};
  for (int j = 0; j < 30; ++j) {
    CHECK(std::string(mj_id2name(&m, mjOBJ_JOINT, j)) == joints[j]);
    CHECK(m.jnt_qposadr[j] == j);
  }
  int hinge = mj_name2id(&m, mjOBJ_JOINT, "door_hinge"), latch = mj_name2id(&m, mjOBJ_JOINT, "latch");
  CHECK(m.dof_frictionloss[hinge] == 2.0);
  CHECK(m.dof_damping[hinge] == 1.0);
  CHECK(m.dof_frictionloss[latch] == 5.0);
  CHECK(m.jnt_range[2 * latch + 1] == 1.8);
}

TEST_CASE("door model: 28 position servos, tendons and contact pairs") {
  const mjModel& m = mj::shared_model(find_builtin("door")->spec());
  for (int i = 0; i < 28; ++i) {
    CAPTURE(i);
    double kp = i < 4 ? 500 : i < 6 ? 10 : 1;
    double bias = i < 4 ? -200 : -kp;
    CHECK(m.actuator_gainprm[mjNGAIN * i] == kp);
    CHECK(m.actuator_biasprm[mjNBIAS * i + 1] == bias);
    CHECK(m.actuator_biastype[i] == mjBIAS_AFFINE);
    CHECK(m.actuator_trnid[2 * i] == i);  // actuator i drives joint i
  }
  CHECK(m.actuator_ctrlrange[2 * 23] == -1.0);  // A_THJ4 takes class main's range
  CHECK(m.actuator_ctrlrange[2 * 27] == -1.571);
  CHECK(m.actuator_ctrlrange[2 * 5 + 1] == 0.61);
  for (int t = 0; t < 44; ++t) CHECK(m.tendon_limited[t] == 1);
  int c = mj_name2id(&m, mjOBJ_TENDON, "T_FFJ1c");
  CHECK(m.tendon_num[c] == 2);
  CHECK(m.wrap_prm[m.tendon_adr[c]] == 0.00705);
  CHECK(m.wrap_prm[m.tendon_adr[c] + 1] == -0.00805);
  CHECK(m.tendon_range[2 * c + 1] == 0.001);
  auto geom = [&](int id) { return std::string(mj_id2name(&m, mjOBJ_GEOM, id)); };
  CHECK(geom(m.pair_geom1[0]) == "C_palm0");
  CHECK(geom(m.pair_geom2[0]) == "C_thdistal");
  CHECK(geom(m.pair_geom1[15]) == geom(m.pair_geom1[16]));  // rf-lf distal listed twice
  for (int p = 0; p < 19; ++p) CHECK(m.pair_dim[p] == 1);
  int hand = mj_name2id(&m, mjOBJ_GEOM, "C_ffdistal");
  CHECK(m.geom_conaffinity[hand] == 0);
  CHECK(m.geom_condim[hand] == 4);
  CHECK(m.geom_group[hand] == 4);
}

TEST_CASE("door model: every site and body position at qpos = 0 (section J3)") {
  Forward f(mj::shared_model(find_builtin("door")->spec()));
  for (const NamedPoint& p : kSitePositions) {
    CAPTURE(p.name);
    int id = mj_name2id(&f.m, mjOBJ_SITE, p.name);
    REQUIRE(id >= 0);
    CHECK(std::fabs(f.d->site_xpos[3 * id] - p.x) < 1e-6);
    CHECK(std::fabs(f.d->site_xpos[3 * id + 1] - p.y) < 1e-6);
    CHECK(std::fabs(f.d->site_xpos[3 * id + 2] - p.z) < 1e-6);
  }
  for (const NamedPoint& p : kBodyPositions) {
    CAPTURE(p.name);
    int id = mj_name2id(&f.m, mjOBJ_BODY, p.name);
    REQUIRE(id >= 0);
    CHECK(std::fabs(f.d->xpos[3 * id] - p.x) < 1e-6);
    CHECK(std::fabs(f.d->xpos[3 * id + 1] - p.y) < 1e-6);
    CHECK(std::fabs(f.d->xpos[3 * id + 2] - p.z) < 1e-6);
  }
  int forearm = mj_name2id(&f.m, mjOBJ_BODY, "forearm");
  CHECK(std::fabs(f.d->xquat[4 * forearm + 2] - 0.706825) < 1e-6);
  int g = mj_name2id(&f.m, mjOBJ_SITE, "S_grasp"), h = mj_name2id(&f.m, mjOBJ_SITE, "S_handle");
  double dist = 0;
  for (int k = 0; k < 3; ++k) dist += std::pow(f.d->site_xpos[3 * g + k] - f.d->site_xpos[3 * h + k], 2);
  CHECK(std::sqrt(dist) == doctest::Approx(0.34447).epsilon(1e-5));
  CHECK(f.d->ncon == 0);
}

// Section J6: a 10 N m opening torque on the hinge for 2 s, the latch held.
double hinge_after_push(double latch_angle) {
  const mjModel& m = mj::shared_model(find_builtin("door")->spec());
  mj::DataPtr d(mj_makeData(&m));
  for (int step = 0; step < 1000; ++step) {
    d->qpos[29] = latch_angle;
    d->qvel[29] = 0.0;
    d->qfrc_applied[28] = 10.0;
    mj_step(&m, d.get());
  }
  return d->qpos[28];
}

TEST_CASE("the bolt blocks the door until the latch is turned") {
  // the fact table's latchtest.c results, to the 4 digits it prints
  CHECK(std::fabs(hinge_after_push(0.0) - 0.0154) < 5e-5);
  CHECK(std::fabs(hinge_after_push(0.8) - 0.0316) < 5e-5);
  CHECK(std::fabs(hinge_after_push(1.6) - 1.5604) < 5e-5);
}

TEST_CASE("door observation, variables and action scaling") {
  DoorEnv env(find_builtin("door")->spec_pointer());
  env.reset(4);
  std::vector<double> a(28, 0.0);
  a[0] = 1.0, a[1] = -1.0, a[4] = 2.0;  // the third is clipped to 1
  env.step(a);
  const mjData& d = env.data();
  const mjModel& m = env.model();
  CHECK(d.ctrl[0] == doctest::Approx(0.5));    // ARTz range (-0.3, 0.5)
  CHECK(d.ctrl[1] == doctest::Approx(-0.75));  // ARRx
  CHECK(d.ctrl[3] == doctest::Approx(0.5));    // ARRz (-1, 2): the middle
  CHECK(d.ctrl[4] == doctest::Approx(0.175));  // WRJ1, clipped
  auto o = env.observation();
  REQUIRE(o.size() == 39);
  for (int i = 0; i < 27; ++i) CHECK(o[i] == d.qpos[i + 1]);
  CHECK(o[27] == d.qpos[29]);
  CHECK(o[28] == d.qpos[28]);
  int g = mj_name2id(&m, mjOBJ_SITE, "S_grasp"), h = mj_name2id(&m, mjOBJ_SITE, "S_handle");
  for (int k = 0; k < 3; ++k) {
    CHECK(o[29 + k] == d.site_xpos[3 * g + k]);
    CHECK(o[32 + k] == d.site_xpos[3 * h + k]);
    CHECK(o[35 + k] == o[29 + k] - o[32 + k]);
  }
  CHECK(o[38] == -1.0);
  auto v = env.variables();
  REQUIRE(v.size() == 39 + 30 + 28 + 28);
  for (int i = 0; i < 30; ++i) CHECK(v[39 + i] == d.qvel[i]);
  for (int i = 0; i < 28; ++i) CHECK(v[69 + i] == d.actuator_force[i]);
  CHECK(v[97 + 4] == 1.0);  // the clipped action
  CHECK(env.reward() == env.expert_reward());
}

TEST_CASE("door reset: the frame moves within its box, the hand starts at rest") {
  DoorEnv env(find_builtin("door")->spec_pointer()), other(find_builtin("door")->spec_pointer());
  const mjModel& m = env.model();
  int frame = mj_name2id(&m, mjOBJ_BODY, "frame");
  for (uint64_t seed = 0; seed < 10; ++seed) {
    env.reset(seed);
    auto p = env.scene();
    CHECK(p[0] >= -0.3);
    CHECK(p[0] < -0.2);
    CHECK(p[1] >= 0.25);
    CHECK(p[1] < 0.35);
    CHECK(p[2] >= 0.252);
    CHECK(p[2] < 0.35);
    CHECK(m.body_pos[3 * frame] == p[0]);
    for (int i = 0; i < 30; ++i) CHECK(env.data().qpos[i] == 0.0);
  }
  // the private model copy keeps instances apart
  other.reset(100);
  env.reset(1);
  CHECK(other.model().body_pos[3 * frame] != env.model().body_pos[3 * frame]);
}

TEST_CASE("door determinism, time limit, success and fitness") {
  DoorEnv a(find_builtin("door")->spec_pointer()), b(find_builtin("door")->spec_pointer());
  a.reset(9), b.reset(9);
  auto meter = std::make_unique<FitnessMeter>(find_builtin("door")->spec(), find_builtin("door")->programs());
  StepResult r;
  for (int t = 0; !r.done(); ++t) {
    std::vector<double> act(28);
    for (int i = 0; i < 28; ++i) act[i] = std::sin(0.05 * t + i);
    r = a.step(act);
    b.step(act);
    meter->observe(a, r);
    if (t == 99) {
      CHECK(std::memcmp(a.variables().data(), b.variables().data(), a.variables().size() * 8) == 0);
    }
  }
  CHECK(r.truncated);
  CHECK(a.episode_step() == 400);
  CHECK(meter->episode_fitness() == 0.0);

  // put the door past the success angle: the next step ends the episode
  a.reset(9);
  meter->begin_episode();
  a.data().qpos[29] = 1.6;
  a.data().qpos[28] = 1.45;
  mj_forward(&a.model(), &a.data());
  r = a.step(std::vector<double>(28, 0.0));
  meter->observe(a, r);
  CHECK(r.terminated);
  CHECK(a.variables()[38] == 1.0);
  CHECK(meter->episode_fitness() == doctest::Approx(1.0));  // one step: counts as 50
}

TEST_CASE("the dense reward of appendix C.3 on hand-computed inputs") {
  std::array<double, 3> d{0.3, 0.4, 0.0};  // distance 0.5
  std::vector<double> qvel(30, 0.1);       // sum of squares 0.3
  // 0.1 * 0.5 - 0.1 * (1.1 - 1.57)^2 - 1e-5 * 0.3 + 2 + 8
  CHECK(expert_door_reward(d, 1.1, qvel) == doctest::Approx(0.05 - 0.1 * 0.47 * 0.47 - 3e-6 + 10));
  CHECK(expert_door_reward(d, 0.1, qvel) == doctest::Approx(0.05 - 0.1 * 1.47 * 1.47 - 3e-6));
  CHECK(expert_door_reward(d, 1.4, qvel) == doctest::Approx(0.05 - 0.1 * 0.17 * 0.17 - 3e-6 + 20));
}

}  // namespace
}  // namespace rv::envs
