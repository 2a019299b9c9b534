// Statistics of the reward's components over a training run: what the
// paper's mutation and crossover prompts show the LLM ("we tracked the
// values of the individual components ... and noted the maximum, mean,
// minimum values observed").
//
// The trainer calls add_step with every step's outputs (total first, then the
// components) and end_episode at each episode boundary. Kept: per output,
// min / mean / max of the step values over the run, and every episode's sum,
// min and max; every `checkpoint_every` episodes a checkpoint records, for
// the episodes since the previous one, the mean episode sum and the min /
// mean / max of the step values. Memory is O(outputs x episodes).
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace rv {

struct Summary {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  double sum = 0;
  uint64_t count = 0;

  void add(double x);
  void merge(const Summary& other);
  double mean() const { return count ? sum / static_cast<double>(count) : 0.0; }
};

struct StatsCheckpoint {
  uint64_t episodes = 0;  // episodes completed when the checkpoint was taken
  uint64_t steps = 0;
  std::vector<Summary> step_values;      // per output, over the interval
  std::vector<double> mean_episode_sum;  // per output, over the interval's episodes
};

class ComponentStats {
 public:
  ComponentStats(std::vector<std::string> output_names, uint64_t checkpoint_every = 10);

  void add_step(std::span<const double> outputs);
  void end_episode();  // no-op when the episode has no steps
  // Closes the current interval as a checkpoint (e.g. at the end of training).
  void checkpoint();

  const std::vector<std::string>& names() const { return names_; }
  const std::vector<Summary>& run() const { return run_; }  // step values over the run
  const std::vector<std::vector<Summary>>& episodes() const { return episodes_; }
  const std::vector<StatsCheckpoint>& checkpoints() const { return checkpoints_; }
  uint64_t steps() const { return steps_; }

  // The whole record as JSON text (for result files).
  std::string to_json() const;
  // Exact state, including the open episode and interval (for checkpoints).
  std::string state_json() const;
  static ComponentStats from_state_json(const std::string& text);

 private:
  std::vector<std::string> names_;
  uint64_t checkpoint_every_;
  uint64_t steps_ = 0;
  std::vector<Summary> run_, episode_, interval_;
  std::vector<double> interval_episode_sums_;
  uint64_t interval_episodes_ = 0;
  std::vector<std::vector<Summary>> episodes_;
  std::vector<StatsCheckpoint> checkpoints_;
};

}  // namespace rv
