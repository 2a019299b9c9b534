// The driving task (envs.md, "Autonomous driving"): a kinematic bicycle car
// on a road map with parked and moving cars, 66 discrete actions (33
// steering angles x throttle off/on), 0.1 s per action. It fills the
// paper's AirSim variables (envs/driving/schema.toml) and a 28-value
// normalised observation for the policy. The same simulator on the single
// loop without traffic is the small `loop` task.
#pragma once

#include <array>
#include <memory>

#include "compiler/support/random.h"
#include "envs/core/env.h"
#include "envs/driving/traffic.h"

namespace rv::envs::driving {

// What the task's simulator.parameters choose (task.toml): the map
// ("street_grid" or "single_loop") and the cars on it; the episode length
// is the task's episode.max_steps.
struct DrivingConfig {
  const RoadMap* map = nullptr;
  int parked_cars = 0;
  int moving_cars = 0;
  int max_steps = 1000;
};

// Throws std::invalid_argument for parameters it does not know.
DrivingConfig driving_config(const TaskSpec& spec);

// Steering command (in [-0.8, 0.8]) and throttle (0 or 1) of action index i.
double action_steer(int index);
double action_throttle(int index);

// The expert reward of appendix C.1 (envs/driving/expert.rv) from its inputs.
double expert_driving_reward(double speed, double min_pos, double distance,
                             std::span<const double, 4> action_list);

inline constexpr int kActions = 66;
inline constexpr int kRays = 9;  // -80..80 degrees from the heading, 20 apart; ray 4 is the front ray
inline constexpr double kRayRange = 20.0;
inline constexpr std::size_t kObservationSize = 28;

class DrivingEnv final : public Env {
 public:
  explicit DrivingEnv(std::shared_ptr<const TaskSpec> spec);

  double expert_reward() const override;
  double step_seconds() const override { return 0.1; }
  std::span<const double> scene() const override { return scene_; }
  std::span<const double> state() const override { return state_; }
  void restore_for_render(std::span<const double> scene, std::span<const double> state) override;

  const RoadMap& map() const { return *config_.map; }
  const Traffic& traffic() const { return traffic_; }
  Box ego_box() const;
  double heading() const { return heading_; }
  double speed() const { return speed_; }
  double steer() const { return steer_; }
  bool collided() const { return collision_; }
  const std::array<double, kRays>& rays() const { return rays_; }

 protected:
  void do_reset(uint64_t seed) override;
  StepResult do_step(std::span<const double> action) override;

 private:
  void integrate(double steer, double throttle);
  bool detect_collision(const RoadQuery& q) const;
  void cast_rays();
  void fill_variables();
  void fill_observation();
  void fill_render_state();

  DrivingConfig config_;
  Traffic traffic_;
  Rng rng_;
  Vec2 pos_;
  double heading_ = 0, speed_ = 0, steer_ = 0, throttle_ = 0, yaw_rate_ = 0, beta_ = 0;
  std::array<double, 4> action_list_{};
  std::array<double, kRays> rays_{};
  std::vector<const Box*> nearby_;  // boxes within ray range, refreshed each step
  RoadQuery road_;
  bool collision_ = false;
  int slow_steps_ = 0;
  std::vector<double> scene_, state_;
};

}  // namespace rv::envs::driving
