#include "bench/handwritten_rewards.h"

#include <cmath>

namespace rv::bench {

namespace {

double std4(const double* v) {
  double m = (v[0] + v[1] + v[2] + v[3]) / 4.0;
  double a = (v[0] - m) * (v[0] - m) + (v[1] - m) * (v[1] - m) + (v[2] - m) * (v[2] - m) +
             (v[3] - m) * (v[3] - m);
  return std::sqrt(a / 4.0);
}

}  // namespace

// Driving slots: speed 6, collision 7, min_pos 8, action_list 12..15.
__attribute__((noinline)) void box13_handwritten(const double* s, double* out) {
  double speed = s[6], min_pos = s[8];
  bool collision = s[7] != 0.0;
  double collision_penalty = collision ? -100.0 : 0.0;
  double inactivity_penalty = speed < 4.5 ? -10.0 : 0.0;
  double speed_score = (9.0 <= speed && speed <= 10.5) ? 1 - std::fabs(speed - 9.75) / 1.75 : -1.0;
  double speed_reward = 2.0 * (1 / (1 + std::exp(-speed_score / 0.5)));
  double position_reward = 1.0 * std::exp(-min_pos / 0.1);
  double smoothness_reward = 0.5 * std::exp(-std4(s + 12) / 0.1);
  double raw = collision_penalty < 0 ? collision_penalty
               : inactivity_penalty < 0
                   ? inactivity_penalty
                   : collision_penalty + inactivity_penalty + speed_reward + position_reward + smoothness_reward;
  out[0] = raw < -1 ? -1 : raw > 1 ? 1 : raw;
  out[1] = collision_penalty;
  out[2] = inactivity_penalty;
  out[3] = speed_reward;
  out[4] = position_reward;
  out[5] = smoothness_reward;
}

// Humanoid: observation at slots 0..375.
__attribute__((noinline)) void box15_handwritten(const double* s, double* out) {
  double speed = s[22], z = s[0];
  const double* o = s + 1;
  double m = (o[0] + o[1] + o[2] + o[3]) / 4.0;
  double var = ((o[0] - m) * (o[0] - m) + (o[1] - m) * (o[1] - m) + (o[2] - m) * (o[2] - m) +
                (o[3] - m) * (o[3] - m)) / 4.0;
  double speed_reward = std::exp(speed * 0.1) - 1;
  double orientation_penalty = -var * 0.05;
  double health_penalty = (1.0 < z && z < 2.0) ? 0.0 : -std::exp(-std::fabs(z - 1.5) * 1.0);
  out[1] = speed_reward;
  out[2] = orientation_penalty;
  out[3] = health_penalty;
  out[0] = speed_reward + orientation_penalty + health_penalty;
}

// Door: observation at slots 0..38.
__attribute__((noinline)) void box17_handwritten(const double* s, double* out) {
  double palm_to_handle = std::sqrt(s[35] * s[35] + s[36] * s[36] + s[37] * s[37]);
  double hinge = s[28];
  double dist_cost = -std::exp(-palm_to_handle / 10.0);
  double hinge_reward = hinge < 1.35 ? std::exp((hinge - 1.35) / 5.0) : 1.0;
  double bonus = hinge >= 1.35 ? 100.0 : 0.0;
  out[1] = dist_cost;
  out[2] = hinge_reward;
  out[3] = bonus;
  out[0] = dist_cost + hinge_reward + bonus;
}

}  // namespace rv::bench
