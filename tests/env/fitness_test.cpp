// The paper's fitness functions (appendix B.2) on hand-built states, with the
// expected values worked out by hand in the comments.
#include <doctest/doctest.h>

#include <vector>

#include "envs/core/fitness.h"

namespace rv::envs {
namespace {

TEST_CASE("Eq. 2: driving step fitness") {
  CHECK(driving_step_fitness(true, 10.0, 0.0) == -1.0);   // collision first
  CHECK(driving_step_fitness(false, 2.4, 0.0) == 0.0);    // below v_min_limit 2.5
  CHECK(driving_step_fitness(false, 15.1, 0.0) == 0.0);   // above v_max_limit 15
  CHECK(driving_step_fitness(false, 10.0, 4.1) == 0.0);   // beyond d_fail 4
  CHECK(driving_step_fitness(false, 10.0, 0.3) == 1.0);   // inside both ranges
  CHECK(driving_step_fitness(false, 8.0, 0.5) == 1.0);    // range edges are inside
  CHECK(driving_step_fitness(false, 11.5, 0.5) == 1.0);
  // 7 m/s: 1 m under 8, speed score 1 - 1/3.5 = 0.7142857; distance score 1
  CHECK(driving_step_fitness(false, 7.0, 0.3) == doctest::Approx((1 - 1 / 3.5 + 1) / 2));
  // 12.5 m/s and 0.75 m: (0.7142857 + (1 - 0.25/0.5)) / 2 = 0.6071429
  CHECK(driving_step_fitness(false, 12.5, 0.75) == doctest::Approx(0.6071428571));
  // 1.2 m from the waypoint: distance score 0, speed score 1
  CHECK(driving_step_fitness(false, 10.0, 1.2) == 0.5);
  // 4 m/s: 4 under 8, speed score max(0, 1 - 4/3.5) = 0
  CHECK(driving_step_fitness(false, 4.0, 0.0) == 0.5);
  CHECK(driving_speed_score(9.0) == 1.0);
  CHECK(driving_distance_score(0.6) == doctest::Approx(0.8));
}

TEST_CASE("Eq. 3: humanoid fitness") {
  std::vector<double> v{1.0, 2.0, 3.0};
  CHECK(humanoid_fitness(v, 3) == 2.0);  // lasted all 3 steps: mean velocity
  CHECK(humanoid_fitness(v, 4) == 0.0);  // fell after 3 of 4 steps
  CHECK(humanoid_fitness({}, 1000) == 0.0);
}

TEST_CASE("Eq. 4: door fitness") {
  CHECK(door_fitness(true, 50) == doctest::Approx(1.0));    // -50/700 + 75/70 = 70/70
  CHECK(door_fitness(true, 400) == doctest::Approx(0.5));   // (-40 + 75) / 70
  CHECK(door_fitness(true, 225) == doctest::Approx(0.75));  // (-22.5 + 75) / 70
  CHECK(door_fitness(true, 10) == doctest::Approx(1.0));    // under T_min counts as 50
  CHECK(door_fitness(false, 100) == 0.0);
}

TEST_CASE("the mean over episodes") {
  std::vector<double> s{0.5, 1.0, 0.0};
  CHECK(mean_fitness(s) == 0.5);
  CHECK(mean_fitness({}) == 0.0);
  CHECK_THROWS_AS(make_fitness_meter("nowhere"), std::invalid_argument);
}

}  // namespace
}  // namespace rv::envs
