#include "envs/driving/traffic.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rv::envs::driving {

namespace {

// IDM parameters (Treiber et al.): maximum acceleration, comfortable braking,
// minimum gap, time headway.
constexpr double kAccel = 1.5, kBrake = 2.0, kMinGap = 2.0, kHeadway = 1.5;
constexpr double kLookAhead = 60.0;

Box car_box(Vec2 centre, Vec2 axis) {
  Box b;
  b.centre = centre;
  b.axis = axis;
  b.half_length = kCarLength / 2;
  b.half_width = kCarWidth / 2;
  return b;
}

}  // namespace

double idm_acceleration(double v, double v0, double gap, double lead_speed) {
  double free = 1.0 - std::pow(v / v0, 4);
  if (gap < 0) return kAccel * free;
  double dv = v - lead_speed;
  double wanted = kMinGap + std::max(0.0, v * kHeadway + v * dv / (2.0 * std::sqrt(kAccel * kBrake)));
  double g = std::max(gap, 0.1);
  return std::max(-8.0, kAccel * (free - (wanted / g) * (wanted / g)));
}

void Traffic::reset(Rng& rng, int parked, int moving, Vec2 start, double keep_clear) {
  parked_.clear();
  std::vector<Pose> spots;
  for (const Pose& p : map_.parking_spots()) {
    if ((p.pos - start).norm() > keep_clear) spots.push_back(p);
  }
  for (int i = 0; i < parked && !spots.empty(); ++i) {
    std::size_t k = rng.below(spots.size());
    double heading = spots[k].heading + (rng.uniform() < 0.5 ? 0.0 : std::numbers::pi);
    parked_.push_back(car_box(spots[k].pos, direction(heading)));
    spots[k] = spots.back();
    spots.pop_back();
  }
  moving_.clear();
  if (map_.ring().empty() || moving <= 0) return;
  double slot = map_.ring().length / moving;
  double phase = rng.uniform(0.0, slot);
  for (int i = 0; i < moving; ++i) {
    MovingCar car;
    car.s = phase + i * slot + rng.uniform(-0.2, 0.2) * slot;
    car.desired = rng.uniform(6.0, 9.0);
    car.speed = car.desired;
    place_on_route(car);
    moving_.push_back(car);
  }
}

void Traffic::place_on_route(MovingCar& car) const {
  Vec2 pos, dir;
  map_.ring().pose(map_.pieces(), car.s, pos, dir);
  car.box = car_box(pos, dir);
}

double Traffic::leader_gap(std::size_t i, const Box& ego, double ego_speed,
                           double& lead_speed) const {
  const MovingCar& me = moving_[i];
  double best = -1.0;
  double length = map_.ring().length;
  for (std::size_t j = 0; j < moving_.size(); ++j) {
    if (j == i) continue;
    double ds = std::fmod(moving_[j].s - me.s + length, length);
    if (ds > 0 && ds < kLookAhead && (best < 0 || ds - kCarLength < best)) {
      best = ds - kCarLength;
      lead_speed = moving_[j].speed;
    }
  }
  Vec2 rel = ego.centre - me.box.centre;
  double along = rel.dot(me.box.axis), lateral = std::fabs(rel.cross(me.box.axis));
  if (along > 0 && along < kLookAhead && lateral < 2.5 && (best < 0 || along - kCarLength < best)) {
    best = along - kCarLength;
    lead_speed = ego_speed * ego.axis.dot(me.box.axis);
  }
  return best;
}

void Traffic::step(double dt, const Box& ego, double ego_speed) {
  std::vector<double>& accel = accel_;
  accel.resize(moving_.size());
  for (std::size_t i = 0; i < moving_.size(); ++i) {
    double lead_speed = 0.0;
    double gap = leader_gap(i, ego, ego_speed, lead_speed);
    accel[i] = idm_acceleration(moving_[i].speed, moving_[i].desired, gap, lead_speed);
  }
  for (std::size_t i = 0; i < moving_.size(); ++i) {
    MovingCar& car = moving_[i];
    car.speed = std::max(0.0, car.speed + accel[i] * dt);
    car.s = std::fmod(car.s + car.speed * dt, map_.ring().length);
    place_on_route(car);
  }
}

void Traffic::set_moving_boxes(const std::vector<Box>& boxes) {
  moving_.assign(boxes.size(), MovingCar{});
  for (std::size_t i = 0; i < boxes.size(); ++i) moving_[i].box = boxes[i];
}

}  // namespace rv::envs::driving
