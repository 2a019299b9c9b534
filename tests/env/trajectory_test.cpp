// Trajectories: record, save, load and replay every environment bit for
// bit; unreadable files are rejected with a clear message.
#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "envs/baseline_policy.h"
#include "envs/core/trajectory.h"
#include "envs/registry.h"

namespace rv::envs {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rv_env_test_" + name)).string();
}

TEST_CASE("record, save, load and replay every environment") {
  for (const auto& task : rv::envs::builtin_tasks()) {
    const rv::envs::Task& e = *task;
    CAPTURE(e.name());
    std::unique_ptr<Env> env = e.make_env();
    env->reset(0);
    env->step(std::vector<double>(env->action_space().action_size(), 0.0));  // total steps != 0
    Policy policy = make_baseline_policy("random", *env, 3);
    Trajectory t = record_episode(*env, 42, policy, 60);
    CHECK(t.total_steps == 1);
    CHECK(t.records() == t.steps() + 1);
    CHECK(t.steps() >= 5);
    std::string path = temp_path(e.name() + ".rvtraj");
    save_trajectory(t, path);
    Trajectory u = load_trajectory(path);
    CHECK(u.env == t.env);
    CHECK(u.seed == 42);
    CHECK(u.scene == t.scene);
    CHECK(u.actions == t.actions);
    CHECK(u.variables == t.variables);
    CHECK(u.states == t.states);
    CHECK(u.flags == t.flags);
    CHECK(u.rewards == t.rewards);
    CHECK(replay_mismatch(u, *make_env(u.task_reference())) == -1);
    // a changed action shows up where it was changed
    u.actions[3 * u.action_size] = env->action_space().kind == SpaceKind::Discrete ? 5 : 0.123;
    CHECK(replay_mismatch(u, *make_env(u.task_reference())) == 3);
    std::filesystem::remove(path);
  }
}

TEST_CASE("the record holds the state a renderer needs") {
  std::unique_ptr<Env> env = make_env("door");
  Trajectory t = record_episode(*env, 1, make_baseline_policy("zero", *env, 0), 3);
  CHECK(t.scene.size() == 3);       // the frame position
  CHECK(t.state_size == 30);        // qpos
  CHECK(t.variable_count == 125);
  std::unique_ptr<Env> driving = make_env("driving");
  Trajectory d = record_episode(*driving, 1, make_baseline_policy("zero", *driving, 0), 3);
  CHECK(d.scene.size() == 3 * 40);  // parked cars
  CHECK(d.state_size == 7 + 3 * 4);  // ego pose and controls, moving cars
}

TEST_CASE("unreadable trajectory files are rejected") {
  std::unique_ptr<Env> env = make_env("loop");
  Trajectory t = record_episode(*env, 1, make_baseline_policy("zero", *env, 0), 5);
  std::string path = temp_path("broken.rvtraj");
  save_trajectory(t, path);
  std::string bytes;
  {
    std::ifstream f(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  auto write = [&](const std::string& b) { std::ofstream(path, std::ios::binary) << b; };
  write(bytes.substr(0, bytes.size() - 10));
  CHECK_THROWS_WITH(load_trajectory(path), doctest::Contains("truncated"));
  write("hello, world, not a trajectory");
  CHECK_THROWS_WITH(load_trajectory(path), doctest::Contains("not a revolvec trajectory file"));
  std::string future = bytes;
  future[8] = 9;
  write(future);
  CHECK_THROWS_WITH(load_trajectory(path), doctest::Contains("version 9"));
  std::string bad_header = bytes;
  bad_header[16] = '#';
  write(bad_header);
  CHECK_THROWS_WITH(load_trajectory(path), doctest::Contains("malformed trajectory header"));
  write(bytes + "x");
  CHECK_THROWS_WITH(load_trajectory(path), doctest::Contains("trailing bytes"));
  std::filesystem::remove(path);
  CHECK_THROWS_WITH(load_trajectory(path), doctest::Contains("cannot open"));
  CHECK_THROWS_AS(make_baseline_policy("scripted", *make_env("humanoid"), 0), std::invalid_argument);
  CHECK_THROWS_AS(make_baseline_policy("clever", *env, 0), std::invalid_argument);
}

}  // namespace
}  // namespace rv::envs
