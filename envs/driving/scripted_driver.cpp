#include "envs/driving/scripted_driver.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "envs/driving/driving_env.h"

namespace rv::envs::driving {

int ScriptedDriver::act(std::span<const double> o) const {
  // the centreline point 10 m ahead, in the car frame (observation 10, 11)
  double x = o[10] * 20, y = o[11] * 20;
  // shift it sideways by the lateral target, across the road direction
  double len = std::max(1e-6, std::hypot(x, y));
  x -= lateral_target * y / len;
  y += lateral_target * x / len;
  double curvature = 2.0 * y / std::max(1e-6, x * x + y * y);
  double sin_beta = std::clamp(curvature * kCarLength / 2, -0.999, 0.999);
  double delta = std::atan(2.0 * std::tan(std::asin(sin_beta)));
  double steer = std::clamp(delta / (40.0 * std::numbers::pi / 180), -0.8, 0.8);
  int column = static_cast<int>(std::lround((steer + 0.8) / 0.05));
  double speed = o[4] * 10, front = o[8 + 6 + kRays / 2] * kRayRange;
  bool throttle = speed < target_speed && !(brake_distance > 0 && front < brake_distance);
  return std::clamp(column, 0, 32) + (throttle ? 33 : 0);
}

}  // namespace rv::envs::driving
