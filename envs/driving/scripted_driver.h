// Hand-written drivers for the driving tasks, the "simple scripted policy"
// baselines of the benchmarks and the environment documentation, and the
// source of long collision-free episodes in tests.
//
// ScriptedDriver reads only the policy's observation: pure pursuit on the
// centreline point 10 m ahead (shifted by a lateral target). It follows a
// road but takes no decisions at junctions. RouteDriver reads the map: at
// every junction ahead it decides once, with a seeded coin, whether to turn,
// turns where the road ends, never enters a dead end and joins the one-way
// ring road only in the direction of its traffic. Both hold the
// target speed with the throttle and lift off when the front ray sees an
// obstacle closer than `brake_distance`.
#pragma once

#include <span>
#include <vector>

#include "compiler/support/random.h"
#include "envs/driving/road_map.h"

namespace rv::envs::driving {

class DrivingEnv;

// The action index that steers towards (x, y) in the car frame.
int pursuit_action(double x, double y, double speed, double front_distance, double target_speed,
                   double brake_distance);

struct ScriptedDriver {
  double target_speed = 9.75;
  double lateral_target = 0.0;   // m, positive to the left of the road direction
  double brake_distance = 0.0;   // m; 0 never brakes for obstacles

  // The action index (0..65) for the observation of a DrivingEnv.
  int act(std::span<const double> observation) const;
};

class RouteDriver {
 public:
  explicit RouteDriver(uint64_t seed, double target_speed = 9.75, double brake_distance = 12.0);
  // Call once per step; a new episode (episode_step() == 0) restarts the route.
  int act(const DrivingEnv& env);

 private:
  void start(const DrivingEnv& env);
  void choose_branch(const RoadMap& map);
  bool dead_end(const RoadMap& map, int piece, double sign) const;
  bool end_continues(const RoadMap& map) const;
  Vec2 target(const RoadMap& map, double distance) const;

  Rng rng_;
  double target_speed_, brake_distance_;
  int piece_ = -1;
  double sign_ = 1, s_ = 0;
  int next_ = -1;                // index of the chosen branch ahead, or -1
  std::vector<int> decided_;     // branches already passed up on this piece
};

}  // namespace rv::envs::driving
