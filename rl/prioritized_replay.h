// Proportional prioritized experience replay (Schaul et al. 2016), as the
// paper's DQN uses it: transition i is sampled with probability
// P(i) = p_i^alpha / sum_k p_k^alpha, where p_i is its last |TD error| plus
// a small epsilon (new transitions get the largest priority seen so far), and
// its loss is weighted by w_i = (N P(i))^-beta / max_k w_k, with beta annealed
// towards 1 over training. Sampling is stratified: the batch splits the total
// priority into equal segments and draws one transition from each.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "compiler/support/random.h"
#include "rl/replay_buffer.h"
#include "rl/sum_tree.h"

namespace rv::rl {

struct PrioritizedSample {
  std::vector<std::size_t> indices;
  std::vector<float> weights;  // importance-sampling weights, max 1
};

class PrioritizedReplay {
 public:
  PrioritizedReplay(std::size_t capacity, std::size_t obs_dim, std::size_t act_dim, double alpha,
                    double epsilon = 1e-6);

  void add(std::span<const float> obs, std::span<const float> action, float reward,
           std::span<const float> next_obs, bool terminated);
  PrioritizedSample sample(std::size_t batch, double beta, Rng& rng) const;
  // New priorities from the TD errors of a sampled batch.
  void update(std::span<const std::size_t> indices, std::span<const float> td_errors);

  const ReplayBuffer& buffer() const { return buffer_; }
  ReplayBuffer& buffer() { return buffer_; }
  double probability(std::size_t index) const { return tree_.get(index) / tree_.total(); }
  double max_priority() const { return max_priority_; }

  // Checkpoint: PREFIX.bin (the transitions) and PREFIX.prio (the priorities).
  void save(const std::string& prefix) const;
  void load(const std::string& prefix);

 private:
  ReplayBuffer buffer_;
  SumTree tree_;
  double alpha_, epsilon_;
  double max_priority_ = 1.0;  // of p^alpha
  std::size_t next_ = 0;
};

}  // namespace rv::rl
