#include "envs/core/fitness.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "envs/schemas.h"

namespace rv::envs {

double driving_speed_score(double speed) {
  const double lo = 8.0, hi = 11.5;  // v_adjusted_min, v_adjusted_max
  if (speed >= lo && speed <= hi) return 1.0;
  double off = speed < lo ? lo - speed : speed - hi;
  return std::max(0.0, 1.0 - off / (hi - lo));
}

double driving_distance_score(double min_pos) {
  const double d_max = 0.5;
  if (min_pos <= d_max) return 1.0;
  return std::max(0.0, 1.0 - (min_pos - d_max) / d_max);
}

double driving_step_fitness(bool collision, double speed, double min_pos) {
  if (collision) return -1.0;
  if (speed < 2.5 || speed > 15.0) return 0.0;
  if (min_pos > 4.0) return 0.0;
  return 0.5 * (driving_speed_score(speed) + driving_distance_score(min_pos));
}

double humanoid_fitness(std::span<const double> x_velocities, int max_steps) {
  if (max_steps <= 0 || x_velocities.size() != static_cast<std::size_t>(max_steps)) return 0.0;
  return std::accumulate(x_velocities.begin(), x_velocities.end(), 0.0) / max_steps;
}

double door_fitness(bool success, int steps) {
  if (!success) return 0.0;
  int s = std::max(steps, 50);
  return -static_cast<double>(s) / 700.0 + 75.0 / 70.0;
}

double mean_fitness(std::span<const double> scores) {
  if (scores.empty()) return 0.0;
  return std::accumulate(scores.begin(), scores.end(), 0.0) / static_cast<double>(scores.size());
}

namespace {

std::size_t slot_of(std::string_view env, std::string_view variable) {
  const Schema* s = builtin_schemas().find(env);
  const SchemaVariable* v = s ? s->find(variable) : nullptr;
  if (!v) throw std::logic_error(fmt::format("schema `{}` has no variable `{}`", env, variable));
  return v->slot;
}

// Eq. 2: the mean of the per-step scores (driving and the loop).
class DrivingMeter final : public FitnessMeter {
 public:
  explicit DrivingMeter(std::string_view env)
      : collision_(slot_of(env, "collision")), speed_(slot_of(env, "speed")),
        min_pos_(slot_of(env, "min_pos")) {}
  void begin_episode() override { sum_ = 0.0, steps_ = 0; }
  void observe(const Env& env, StepResult) override {
    auto v = env.variables();
    sum_ += driving_step_fitness(v[collision_] != 0.0, v[speed_], v[min_pos_]);
    ++steps_;
  }
  double episode_fitness() const override { return steps_ ? sum_ / steps_ : 0.0; }

 private:
  std::size_t collision_, speed_, min_pos_;
  double sum_ = 0.0;
  int steps_ = 0;
};

// Eq. 3.
class HumanoidMeter final : public FitnessMeter {
 public:
  explicit HumanoidMeter(int max_steps) : vx_(slot_of("humanoid", "x_velocity")), max_(max_steps) {}
  void begin_episode() override { velocities_.clear(), fell_ = false; }
  void observe(const Env& env, StepResult r) override {
    velocities_.push_back(env.variables()[vx_]);
    fell_ = fell_ || r.terminated;
  }
  double episode_fitness() const override {
    return fell_ ? 0.0 : humanoid_fitness(velocities_, max_);
  }

 private:
  std::size_t vx_;
  int max_;
  std::vector<double> velocities_;
  bool fell_ = false;
};

// Eq. 4: success is the hinge reaching 1.35 rad, which ends the episode.
class DoorMeter final : public FitnessMeter {
 public:
  DoorMeter() : hinge_(slot_of("door", "door_hinge_angle")) {}
  void begin_episode() override { success_ = false, steps_ = 0; }
  void observe(const Env& env, StepResult) override {
    if (success_) return;
    ++steps_;
    success_ = env.variables()[hinge_] >= 1.35;
  }
  double episode_fitness() const override { return door_fitness(success_, steps_); }

 private:
  std::size_t hinge_;
  bool success_ = false;
  int steps_ = 0;
};

// The pendulum: the fraction of the 1000 steps the pole stayed up.
class PendulumMeter final : public FitnessMeter {
 public:
  void begin_episode() override { steps_ = 0; }
  void observe(const Env&, StepResult r) override { steps_ += r.terminated ? 0 : 1; }
  double episode_fitness() const override { return steps_ / 1000.0; }

 private:
  int steps_ = 0;
};

}  // namespace

std::unique_ptr<FitnessMeter> make_fitness_meter(std::string_view env) {
  std::unique_ptr<FitnessMeter> m;
  if (env == "driving" || env == "loop") m = std::make_unique<DrivingMeter>(env);
  else if (env == "humanoid") m = std::make_unique<HumanoidMeter>(1000);
  else if (env == "door") m = std::make_unique<DoorMeter>();
  else if (env == "pendulum") m = std::make_unique<PendulumMeter>();
  else throw std::invalid_argument(fmt::format("no fitness function for environment `{}`", env));
  m->begin_episode();
  return m;
}

}  // namespace rv::envs
