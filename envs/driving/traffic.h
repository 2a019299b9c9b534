// The other cars of the driving simulator: parked cars (static boxes placed
// at random each episode) and moving cars that follow the map's ring route
// with the intelligent driver model (IDM), keeping their distance to the car
// ahead of them, the ego car included.
#pragma once

#include <vector>

#include "compiler/support/random.h"
#include "envs/driving/road_map.h"

namespace rv::envs::driving {

inline constexpr double kCarLength = 4.6;
inline constexpr double kCarWidth = 1.9;

struct MovingCar {
  double s = 0;        // arc length along the ring route
  double speed = 0;
  double desired = 0;  // IDM desired speed, 6-9 m/s
  Box box;
};

// IDM acceleration for speed v, desired speed v0, gap to the leader (bumper
// to bumper, m) and the leader's speed; gap < 0 means no leader.
double idm_acceleration(double v, double v0, double gap, double lead_speed);

class Traffic {
 public:
  explicit Traffic(const RoadMap& map) : map_(map) {}

  // Places `parked` cars on free parking spots farther than `keep_clear` from
  // `start`, and `moving` cars spread along the ring route.
  void reset(Rng& rng, int parked, int moving, Vec2 start, double keep_clear);
  // Advances the moving cars by dt; `ego` is a leader when it is in their way.
  void step(double dt, const Box& ego, double ego_speed);

  const std::vector<Box>& parked() const { return parked_; }
  const std::vector<MovingCar>& moving() const { return moving_; }
  // Replaces the cars with recorded ones (rendering a trajectory).
  void set_parked(std::vector<Box> boxes) { parked_ = std::move(boxes); }
  void set_moving_boxes(const std::vector<Box>& boxes);

 private:
  void place_on_route(MovingCar& car) const;
  double leader_gap(std::size_t i, const Box& ego, double ego_speed, double& lead_speed) const;

  const RoadMap& map_;
  std::vector<Box> parked_;
  std::vector<MovingCar> moving_;
  std::vector<double> accel_;  // scratch, kept to avoid allocating per step
};

}  // namespace rv::envs::driving
