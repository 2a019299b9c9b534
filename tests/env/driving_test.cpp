// The driving simulator and the loop task: action decoding, map queries,
// sensors, determinism, reset ranges, termination rules, the expert reward
// on hand-computed inputs, and that the scripted driver completes episodes.
#include <doctest/doctest.h>

#include "envs/registry.h"
#include "envs/task/fitness_meter.h"

#include <cmath>
#include <cstring>

#include "envs/driving/driving_env.h"
#include "envs/driving/scripted_driver.h"

namespace rv::envs::driving {
namespace {

std::vector<double> run(DrivingEnv& env, uint64_t seed, int steps) {
  env.reset(seed);
  std::vector<double> trace(env.variables().begin(), env.variables().end());
  Rng pick(seed + 99);
  for (int i = 0; i < steps && !env.episode_over(); ++i) {
    // mostly straight with throttle pulses, so episodes last a while
    int column = 14 + static_cast<int>(pick.below(5));
    env.step_index(column + (pick.uniform() < 0.4 ? 33 : 0));
    trace.insert(trace.end(), env.variables().begin(), env.variables().end());
    trace.insert(trace.end(), env.observation().begin(), env.observation().end());
  }
  return trace;
}

TEST_CASE("66 actions: 33 steering values by throttle off/on") {
  CHECK(action_steer(0) == doctest::Approx(-0.8));
  CHECK(action_throttle(0) == 0.0);
  CHECK(action_steer(16) == doctest::Approx(0.0));
  CHECK(action_steer(32) == doctest::Approx(0.8));
  CHECK(action_throttle(32) == 0.0);
  CHECK(action_steer(33) == doctest::Approx(-0.8));
  CHECK(action_throttle(33) == 1.0);
  CHECK(action_steer(65) == doctest::Approx(0.8));
  CHECK(action_throttle(65) == 1.0);
  DrivingEnv env(find_builtin("driving")->spec_pointer());
  CHECK(env.action_space().describe() == "Discrete(66)");
  CHECK(env.observation_size() == 28);
  CHECK(env.variable_count() == 19);
}

TEST_CASE("the street grid: waypoints every 0.5 m, nearest-waypoint and offset queries") {
  const RoadMap& map = *driving_config(find_builtin("driving")->spec()).map;
  const auto& w = map.waypoints();
  CHECK(w.size() > 3000);
  for (const RoadPiece& p : map.pieces()) CHECK(p.spacing() <= 0.5 + 1e-12);
  // on the middle street y = 0, waypoints sit at whole and half metres
  RoadQuery q = map.query({50.0, 0.3});
  CHECK(q.min_pos == doctest::Approx(0.3));
  CHECK(q.offset == doctest::Approx(0.3));
  CHECK(std::fabs(q.signed_offset) == doctest::Approx(0.3));
  q = map.query({50.25, 0.0});
  CHECK(q.min_pos == doctest::Approx(0.25));
  CHECK(q.offset == doctest::Approx(0.0));
  q = map.query({60.0, -5.0});
  CHECK(q.offset == doctest::Approx(5.0));  // off the road
  // inside the corner arc of radius 12 at (116, -116): 1 m inside its centreline
  q = map.query({116.0 + 11.0 * std::cos(-0.7), -116.0 + 11.0 * std::sin(-0.7)});
  CHECK(q.offset == doctest::Approx(1.0));
  CHECK(map.ring().length == doctest::Approx(4 * (256 - 24) + 2 * std::numbers::pi * 12));
  CHECK(map.parking_spots().size() > 80);
}

TEST_CASE("the front ray measures from the front bumper to the nearest box") {
  DrivingEnv env(find_builtin("driving")->spec_pointer());
  env.reset(3);
  // ego at (40, 0) heading east, a parked car 15 m ahead and one 1 m to the side
  std::vector<double> scene{55.0, 0.0, 0.0, 44.0, 3.5, 0.0};
  std::vector<double> state{40.0, 0.0, 0.0, 9.0, 0.0, 1.0, 0.0};
  env.restore_for_render(scene, state);
  CHECK(env.rays()[kRays / 2] == doctest::Approx(55.0 - 2.3 - 42.3));  // rear 52.7, bumper 42.3
  CHECK(env.rays()[kRays / 2 + 1] == doctest::Approx(20.0));  // +20 degrees passes over it
  // the side car is 3.5 m left; the +80 degree ray from (42.3, 0) hits its right side at y 2.55
  double t = 2.55 / std::sin(80.0 * std::numbers::pi / 180);
  CHECK(env.rays()[kRays - 1] == doctest::Approx(t));
}

TEST_CASE("same seed, same trajectory bit for bit; other seeds differ") {
  DrivingEnv a(find_builtin("driving")->spec_pointer()), b(find_builtin("driving")->spec_pointer());
  std::vector<double> ta = run(a, 7, 300), tb = run(b, 7, 300);
  b.set_total_steps(0);
  REQUIRE(ta.size() > 19 * 50);
  // total_step_counter differs between instances only through their history
  DrivingEnv c(find_builtin("driving")->spec_pointer());
  std::vector<double> tc = run(c, 7, 300);
  REQUIRE(ta.size() == tc.size());
  CHECK(std::memcmp(ta.data(), tc.data(), ta.size() * sizeof(double)) == 0);
  CHECK(a.scene().size() == 40 * 3);
  DrivingEnv d(find_builtin("driving")->spec_pointer());
  d.reset(8);
  std::vector<double> s7(a.scene().begin(), a.scene().end());
  a.reset(7);
  CHECK(std::vector<double>(a.scene().begin(), a.scene().end()) == s7);
  CHECK(std::vector<double>(d.scene().begin(), d.scene().end()) != s7);
}

TEST_CASE("reset: a rolling start near the middle junction, along a street") {
  DrivingEnv env(find_builtin("driving")->spec_pointer());
  for (uint64_t seed = 0; seed < 40; ++seed) {
    env.reset(seed);
    auto v = env.variables();
    CHECK(v[6] >= 6.0);  // speed
    CHECK(v[6] < 8.0);
    CHECK(std::hypot(v[0], v[1]) < 19.0);
    CHECK(std::hypot(v[0], v[1]) > 7.0);
    CHECK(v[8] < 0.75);  // min_pos: lateral offset at most 0.5
    CHECK(v[7] == 0.0);
    CHECK(v[17] == 0.0);
    for (int i = 12; i < 16; ++i) CHECK(v[i] == 0.0);
    double yaw = std::fmod(std::fabs(v[4]) + 360.0, 90.0);
    CHECK((yaw < 3.01 || yaw > 86.99));  // within 3 degrees of a street direction
    for (const Box& b : env.traffic().parked()) CHECK((b.centre - Vec2{v[0], v[1]}).norm() > 25.0);
  }
}

TEST_CASE("action_list: four copies of the first command, then a sliding window") {
  DrivingEnv env(find_builtin("driving")->spec_pointer());
  env.reset(1);
  env.step_index(20 + 33);  // steer -0.8 + 1.0 = 0.2
  auto v = env.variables();
  for (int i = 12; i < 16; ++i) CHECK(v[i] == doctest::Approx(0.2));
  env.step_index(10);  // -0.3
  CHECK(v[15] == doctest::Approx(-0.3));
  CHECK(v[14] == doctest::Approx(0.2));
  CHECK(v[17] == 2.0);
  CHECK(v[16] == 2.0);
}

TEST_CASE("termination: leaving the road, stopping, and the time limit") {
  DrivingEnv env(find_builtin("driving")->spec_pointer());
  env.reset(2);
  StepResult r;
  while (!r.done()) r = env.step_index(65);  // full left, full throttle
  CHECK(r.terminated);
  CHECK(env.variables()[7] == 1.0);
  CHECK(env.episode_step() < 60);

  env.reset(2);
  r = {};
  RouteDriver coast(2, 0.0);  // keeps to the road, never opens the throttle
  while (!r.done()) r = env.step_index(coast.act(env));
  CHECK(r.terminated);
  CHECK(env.variables()[7] == 0.0);
  CHECK(env.variables()[6] < 2.0);

  DrivingEnv loop(find_builtin("loop")->spec_pointer());
  ScriptedDriver driver;
  auto meter = std::make_unique<FitnessMeter>(find_builtin("loop")->spec(), find_builtin("loop")->programs());
  loop.reset(5);
  r = {};
  while (!r.done()) {
    r = loop.step_index(driver.act(loop.observation()));
    meter->observe(loop, r);
  }
  CHECK(r.truncated);
  CHECK(loop.episode_step() == 500);
  CHECK(meter->episode_fitness() > 0.8);
}

TEST_CASE("a car in the way is a collision before the road edge") {
  DrivingEnv env(find_builtin("driving")->spec_pointer());
  ScriptedDriver driver;
  driver.lateral_target = 3.0;  // drive in the parking lane
  int car_collisions = 0;
  for (uint64_t seed = 0; seed < 20 && car_collisions == 0; ++seed) {
    env.reset(seed);
    StepResult r;
    while (!r.done()) r = env.step_index(driver.act(env.observation()));
    if (r.terminated && env.variables()[7] == 1.0) {
      RoadQuery q = env.map().query({env.variables()[0], env.variables()[1]});
      if (q.offset > env.map().half_width()) continue;
      bool touching = false;
      for (const Box& b : env.traffic().parked()) touching = touching || overlap(env.ego_box(), b);
      for (const MovingCar& c : env.traffic().moving()) touching = touching || overlap(env.ego_box(), c.box);
      CHECK(touching);
      ++car_collisions;
    }
  }
  CHECK(car_collisions == 1);
}

TEST_CASE("the expert reward of appendix C.1 on hand-computed inputs") {
  std::array<double, 4> straight{0, 0, 0, 0};
  // r_pos = exp(-0.2 (0.25 - 0.25)) = 1, r_speed = 1, r_sensor = 0.5, r_sm = 0
  CHECK(expert_driving_reward(9.5, 0.5, 20.0, straight) == doctest::Approx(0.44 + 0.98 + 0.24));
  // r_pos = exp(-0.15) = 0.860707976, r_speed = -3/9, r_sensor = -3/6, std = 0.1 -> r_sm = -0.05
  std::array<double, 4> zigzag{0.1, -0.1, 0.1, -0.1};
  CHECK(expert_driving_reward(6.0, 1.0, 3.0, zigzag) ==
        doctest::Approx(0.44 * 0.860707976 - 0.76 * 0.05 - 0.98 / 3 - 0.48 * 0.5));
  // above 10.5: -(12 - 10.5) / 12 = -0.125
  CHECK(expert_driving_reward(12.0, 0.5, 20.0, straight) ==
        doctest::Approx(0.44 - 0.98 * 0.125 + 0.24));
  // the environment's reward is the expert reward of its variables
  DrivingEnv env(find_builtin("driving")->spec_pointer());
  env.reset(4);
  for (int i = 0; i < 20; ++i) {
    env.step_index(16 + 33 * (i % 2));
    auto v = env.variables();
    std::span<const double, 4> list(v.data() + 12, 4);
    CHECK(env.reward() == expert_driving_reward(v[6], v[8], v[18], list));
  }
}

}  // namespace
}  // namespace rv::envs::driving
