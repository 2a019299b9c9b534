#include "envs/driving/scripted_driver.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "envs/driving/driving_env.h"

namespace rv::envs::driving {

int pursuit_action(double x, double y, double speed, double front, double target_speed,
                   double brake_distance) {
  double curvature = 2.0 * y / std::max(1e-6, x * x + y * y);
  double sin_beta = std::clamp(curvature * kCarLength / 2, -0.999, 0.999);
  double delta = std::atan(2.0 * std::tan(std::asin(sin_beta)));
  double steer = std::clamp(delta / (40.0 * std::numbers::pi / 180), -0.8, 0.8);
  int column = std::clamp(static_cast<int>(std::lround((steer + 0.8) / 0.05)), 0, 32);
  bool throttle = speed < target_speed && !(brake_distance > 0 && front < brake_distance);
  return column + (throttle ? 33 : 0);
}

int ScriptedDriver::act(std::span<const double> o) const {
  // the centreline point 10 m ahead, in the car frame (observation 10, 11)
  double x = o[10] * 20, y = o[11] * 20;
  double len = std::max(1e-6, std::hypot(x, y));
  double sx = x - lateral_target * y / len, sy = y + lateral_target * x / len;
  return pursuit_action(sx, sy, o[4] * 10, o[8 + 6 + kRays / 2] * kRayRange, target_speed,
                        brake_distance);
}

RouteDriver::RouteDriver(uint64_t seed, double target_speed, double brake_distance)
    : rng_(seed), target_speed_(target_speed), brake_distance_(brake_distance) {}

void RouteDriver::start(const DrivingEnv& env) {
  Box ego = env.ego_box();
  RoadQuery q = env.map().query(ego.centre);
  piece_ = q.piece;
  sign_ = q.tangent.dot(ego.axis) >= 0 ? 1.0 : -1.0;
  next_ = -1;
  decided_.clear();
}

// True when travelling along `piece` in direction `sign` leads nowhere, or
// against the flow of the one-way ring road.
bool RouteDriver::dead_end(const RoadMap& map, int piece, double sign) const {
  for (const Route::Leg& leg : map.ring().legs) {
    if (leg.piece == piece && (leg.forward ? 1.0 : -1.0) != sign) return true;
  }
  bool arc = map.pieces()[piece].kind == RoadPiece::Kind::Arc;
  // a junction arc is a dead end when every street it leads into is one
  return std::none_of(map.branches().begin(), map.branches().end(), [&](const Branch& b) {
    return b.from == piece && b.sign == sign && !(arc && dead_end(map, b.to, b.to_sign));
  });
}

// True when the current piece's far end carries on into a road that is not a dead end.
bool RouteDriver::end_continues(const RoadMap& map) const {
  double end = sign_ > 0 ? map.pieces()[piece_].length : 0.0;
  return std::any_of(map.branches().begin(), map.branches().end(), [&](const Branch& b) {
    return b.from == piece_ && b.sign == sign_ && std::fabs(b.s - end) < 1e-6 &&
           !dead_end(map, b.to, b.to_sign);
  });
}

void RouteDriver::choose_branch(const RoadMap& map) {
  const auto& branches = map.branches();
  double end = sign_ > 0 ? map.pieces()[piece_].length : 0.0;
  std::vector<int> ahead;
  for (int i = 0; i < static_cast<int>(branches.size()); ++i) {
    const Branch& b = branches[i];
    double d = (b.s - s_) * sign_;
    if (b.from != piece_ || b.sign != sign_ || d <= 0 || d > 20) continue;
    if (std::find(decided_.begin(), decided_.end(), i) != decided_.end()) continue;
    if (dead_end(map, b.to, b.to_sign)) continue;
    ahead.push_back(i);
  }
  if (ahead.empty()) return;
  rng_.shuffle(ahead);
  bool straight_on = end_continues(map);
  for (int i : ahead) {
    bool at_end = std::fabs(branches[i].s - end) < 1e-6;
    if (at_end || !straight_on || rng_.uniform() < 0.5) {
      next_ = i;
      return;
    }
    decided_.push_back(i);
  }
}

Vec2 RouteDriver::target(const RoadMap& map, double distance) const {
  const RoadPiece& p = map.pieces()[piece_];
  if (next_ >= 0) {
    const Branch& b = map.branches()[next_];
    double d = (b.s - s_) * sign_;
    if (d < distance) {
      const RoadPiece& t = map.pieces()[b.to];
      return t.point_at(std::clamp(b.to_s + b.to_sign * (distance - d), 0.0, t.length));
    }
  }
  return p.point_at(std::clamp(s_ + sign_ * distance, 0.0, p.length));
}

int RouteDriver::act(const DrivingEnv& env) {
  const RoadMap& map = env.map();
  Box ego = env.ego_box();
  if (env.episode_step() == 0 || piece_ < 0) start(env);
  double offset;
  s_ = map.project(piece_, ego.centre, offset);
  if (next_ >= 0 && (map.branches()[next_].s - s_) * sign_ <= 0) {
    const Branch& b = map.branches()[next_];
    piece_ = b.to, sign_ = b.to_sign;
    s_ = map.project(piece_, ego.centre, offset);
    next_ = -1;
    decided_.clear();
  }
  if (next_ < 0) choose_branch(map);
  Vec2 rel = target(map, 7.0) - ego.centre;
  double x = rel.dot(ego.axis), y = rel.dot(ego.side());
  return pursuit_action(x, y, env.speed(), env.rays()[kRays / 2], target_speed_, brake_distance_);
}

}  // namespace rv::envs::driving
