// A hand-written driver for the driving tasks, reading only the policy's
// observation: pure pursuit on the centreline point 10 m ahead (shifted by a
// lateral target), throttle on below the target speed, off when the front
// ray sees an obstacle closer than `brake_distance`. Benchmarks and the
// environment documentation use it as the "simple scripted policy" baseline;
// tests use it to produce long, collision-free episodes.
#pragma once

#include <span>

namespace rv::envs::driving {

struct ScriptedDriver {
  double target_speed = 9.75;
  double lateral_target = 0.0;   // m, positive to the left of the road direction
  double brake_distance = 0.0;   // m; 0 never brakes for obstacles

  // The action index (0..65) for the observation of a DrivingEnv.
  int act(std::span<const double> observation) const;
};

}  // namespace rv::envs::driving
