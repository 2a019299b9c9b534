// The generic MuJoCo task's variable sources against MuJoCo itself. The
// stress test: the built-in humanoid, written as a folder with no C++
// (tests/data/tasks/humanoid_mjcf), steps exactly as the built-in does on
// the same seed: the same variables, observation, Gymnasium-v4 reward,
// termination and the same fitness, for still, gentle and out-of-bounds
// actions. (Its truncation is task.toml's max_steps; a humanoid under these
// open-loop actions falls long before step 1000.) Then the sources the
// humanoid does not use: body velocities, contact, sensors, time, body
// orientation, and a keyframe as the initial state.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "envs/registry.h"
#include "envs/mujoco/mujoco_env.h"
#include "envs/task/fitness_meter.h"

namespace rv::envs {
namespace {

const std::string kFolder = std::string(REVOLVEC_SOURCE_DIR) + "/tests/data/tasks/humanoid_mjcf";

// Some actions leave the box, so both must pass the raw action on alike.
std::vector<double> gait(int step, double amplitude) {
  std::vector<double> a(17);
  for (int i = 0; i < 17; ++i) a[i] = amplitude * std::sin(0.25 * step + 0.7 * i);
  return a;
}

bool same(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
}

struct Episode {
  int steps = 0;
  bool terminated = false, truncated = false;
  double fitness = 0;
};

// Steps both until the built-in's episode ends; every step must agree.
Episode step_alike(Env& builtin, Env& folder, uint64_t seed, double amplitude, int max_steps) {
  const Task& b = *find_builtin("humanoid");
  std::shared_ptr<const Task> f = load_task(kFolder);
  FitnessMeter bm(b.spec(), b.programs()), fm(f->spec(), f->programs());
  builtin.reset(seed), folder.reset(seed);
  bm.begin_episode(), fm.begin_episode();
  REQUIRE(same(builtin.variables(), folder.variables()));
  REQUIRE(same(builtin.observation(), folder.observation()));
  Episode e;
  for (int t = 0; t < max_steps; ++t) {
    std::vector<double> a = gait(t, amplitude);
    StepResult rb = builtin.step(a), rf = folder.step(a);
    CAPTURE(t);
    REQUIRE(same(builtin.variables(), folder.variables()));
    REQUIRE(same(builtin.observation(), folder.observation()));
    REQUIRE(builtin.reward() == folder.reward());
    REQUIRE(builtin.expert_reward() == folder.expert_reward());
    REQUIRE(rb.terminated == rf.terminated);
    REQUIRE(rb.truncated == rf.truncated);
    bm.observe(builtin, rb), fm.observe(folder, rf);
    e.steps = t + 1, e.terminated = rb.terminated, e.truncated = rb.truncated;
    if (rb.done()) break;
  }
  CHECK(bm.episode_fitness() == fm.episode_fitness());
  CHECK(bm.success() == fm.success());
  e.fitness = bm.episode_fitness();
  return e;
}

TEST_CASE("the humanoid as a task folder steps exactly as the built-in humanoid") {
  std::unique_ptr<Env> builtin = make_env("humanoid");
  std::unique_ptr<Env> folder = make_env(kFolder);
  REQUIRE(folder->variable_count() == builtin->variable_count());
  REQUIRE(folder->observation_size() == builtin->observation_size());
  int falls = 0;
  for (uint64_t seed : {1u, 2u, 3u}) {
    for (double amplitude : {0.0, 0.3, 0.9}) {
      CAPTURE(seed);
      CAPTURE(amplitude);
      Episode e = step_alike(*builtin, *folder, seed, amplitude, 1000);
      falls += e.terminated;
    }
  }
  CHECK(falls > 0);  // termination was exercised, not only the stepping
}

TEST_CASE("body velocities read as MuJoCo's mj_objectVelocity gives them, slot for slot") {
  std::unique_ptr<Env> env = make_env(std::string(REVOLVEC_SOURCE_DIR) + "/tests/data/tasks/velocities");
  const auto& mj_env = dynamic_cast<const mj::MujocoEnv&>(*env);
  const mjModel& m = mj_env.model();
  int bodies[2] = {mj_name2id(&m, mjOBJ_BODY, "upper_arm"), mj_name2id(&m, mjOBJ_BODY, "forearm")};
  env->reset(5);
  double moving = 0;
  for (int t = 0; t < 20; ++t) {
    std::vector<double> a = {std::sin(0.3 * t), std::cos(0.2 * t)};
    env->step(a);
    std::span<const double> v = env->variables();  // link_linvel (6), link_angvel (6), forearm_angvel (3), action
    for (int k = 0; k < 2; ++k) {
      double want[6];
      mj_objectVelocity(&m, &mj_env.data(), mjOBJ_BODY, bodies[k], want, 0);
      for (int i = 0; i < 3; ++i) {
        CHECK(v[static_cast<std::size_t>(3 * k + i)] == want[3 + i]);      // linear
        CHECK(v[static_cast<std::size_t>(6 + 3 * k + i)] == want[i]);      // angular
        if (k == 1) CHECK(v[static_cast<std::size_t>(12 + i)] == want[i]);
        moving += std::fabs(want[i]) + std::fabs(want[3 + i]);
      }
    }
  }
  CHECK(moving > 1.0);  // the links did move
}

TEST_CASE("contact, sensor, time and body_quat sources, and a keyframe as the initial state") {
  std::unique_ptr<Env> env = make_env(std::string(REVOLVEC_SOURCE_DIR) + "/tests/data/tasks/sources");
  const auto& mj_env = dynamic_cast<const mj::MujocoEnv&>(*env);
  const mjModel& m = mj_env.model();
  const mjData& d = mj_env.data();
  int box = mj_name2id(&m, mjOBJ_BODY, "box");
  env->reset(1);
  // Slots: touching, readings (4), spin_reading, clock, orientation (4), height, action.
  std::span<const double> v = env->variables();
  CHECK(v[11] == 0.2);  // height: the keyframe's qpos, not the model's
  CHECK(d.qpos[1] == 0.3);
  CHECK(v[0] == 0.0);   // in the air
  const double w0 = v[7];
  bool landed = false;
  for (int t = 0; t < 150; ++t) {
    env->step(std::vector<double>{1.0});
    v = env->variables();
    for (int k = 0; k < 4; ++k) CHECK(v[static_cast<std::size_t>(1 + k)] == d.sensordata[k]);
    CHECK(v[5] == d.sensordata[3]);
    CHECK(v[6] == d.time);
    for (int k = 0; k < 4; ++k) CHECK(v[static_cast<std::size_t>(7 + k)] == d.xquat[4 * box + k]);
    bool touching = false;
    for (int c = 0; c < d.ncon; ++c) touching |= d.contact[c].geom1 != d.contact[c].geom2;
    CHECK(v[0] == (touching ? 1.0 : 0.0));
    landed |= v[0] == 1.0;
  }
  CHECK(landed);
  CHECK(d.time == doctest::Approx(1.5));
  CHECK(std::fabs(v[7] - w0) > 0.05);  // the motor turned the box: its orientation moved
}

}  // namespace
}  // namespace rv::envs
