// The fitness of episodes as a task defines it ([fitness] and
// episode.success_when in task.toml, envs/core/task_spec.h): the per-step
// value program evaluated after every step on the task's variables and the
// episode variables, aggregated over the episode (mean, sum, final, min or
// max, divided by `divide_by`), and replaced by `otherwise` when the
// episode must succeed and did not. Success is episode.success_when, or
// else the fitness program's own `success = c` output, at the last step. Fitness never reads the reward, only
// what the policy did; the same meter serves every task, built-in or not.
#pragma once

#include <memory>
#include <vector>

#include "envs/core/env.h"
#include "envs/core/task_spec.h"
#include "envs/task/task_programs.h"

namespace rv::envs {

class FitnessMeter {
 public:
  FitnessMeter(const TaskSpec& spec, const TaskPrograms& programs);
  void begin_episode();
  // Call after every step with the result that step returned.
  void observe(const Env& env, StepResult result);
  // The episode's fitness (once it is over; before, "so far").
  double episode_fitness() const;
  // success_when held at the last step observed (false without one).
  bool success() const { return success_; }

 private:
  const FitnessSpec fitness_;
  std::shared_ptr<CompiledReward> value_, condition_;
  std::vector<double> slots_, out_;
  double aggregate_ = 0;
  int steps_ = 0;
  bool success_ = false;
};

// The mean over evaluation episodes (0 for none).
double mean_fitness(std::span<const double> episode_scores);

}  // namespace rv::envs
