// The paper's automatic fitness functions (appendix B.2, Eq. 2-4) and the
// meter that accumulates them over an episode.
//
// Fitness is what REvolve Auto ranks reward programs by: it never reads the
// reward, only what the policy did. The per-environment formulas are free
// functions so tests can check them on hand-built states; FitnessMeter feeds
// them from an environment's variables after every step.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "envs/core/env.h"

namespace rv::envs {

// Eq. 2 (table 5), one driving step: -1 on a collision, 0 outside the speed
// limits [2.5, 15] m/s or farther than 4 m from the nearest waypoint, else the
// mean of the speed score (1 inside [8, 11.5]) and the distance score (1 up to
// 0.5 m, falling to 0 at 1 m).
double driving_step_fitness(bool collision, double speed, double min_pos);
double driving_speed_score(double speed);
double driving_distance_score(double min_pos);

// Eq. 3: the mean forward velocity over the episode if it lasted all
// `max_steps` steps, else 0.
double humanoid_fitness(std::span<const double> x_velocities, int max_steps);

// Eq. 4: -steps/700 + 75/70 on success in `steps` steps (1.0 at 50, 0.5 at 400;
// fewer than 50 steps count as 50), 0 without success.
double door_fitness(bool success, int steps);

// Accumulates one episode's fitness from the environment's state after each
// step. Create with make_fitness_meter(env.name()).
class FitnessMeter {
 public:
  virtual ~FitnessMeter() = default;
  virtual void begin_episode() = 0;
  // Call after every step with the result that step returned.
  virtual void observe(const Env& env, StepResult result) = 0;
  // The episode's fitness (valid once the episode is over, or at any time as
  // "fitness so far" for Eq. 2).
  virtual double episode_fitness() const = 0;
};

// Throws std::invalid_argument for an unknown environment name.
std::unique_ptr<FitnessMeter> make_fitness_meter(std::string_view env);

// The mean over evaluation episodes (0 for none).
double mean_fitness(std::span<const double> episode_scores);

}  // namespace rv::envs
