// What a trainer holds to get a reward each step: the compiled program, the
// non-finite policy with its counts, and the component statistics, behind one
// call. One evaluator per training thread (the counts and statistics are its
// own); many evaluators may share one CompiledReward.
#pragma once

#include <span>
#include <vector>

#include "runtime/jit/compiled_reward.h"
#include "runtime/nonfinite.h"
#include "runtime/stats/component_stats.h"

namespace rv {

class RewardEvaluator {
 public:
  RewardEvaluator(const CompiledReward& reward, NonFiniteOptions policy = {},
                  uint64_t checkpoint_every = 10);

  // Evaluates one step on the environment's slots, applies the policy,
  // records the outputs, and returns the total fed to the learner.
  double step(std::span<const double> slots);
  void end_episode() { stats_.end_episode(); }

  // The last step's outputs (total first), after the policy.
  std::span<const double> outputs() const { return out_; }
  const std::vector<NonFiniteCounts>& nonfinite_counts() const { return counts_; }
  void set_nonfinite_counts(std::vector<NonFiniteCounts> counts) { counts_ = std::move(counts); }
  uint64_t nonfinite_replacements() const;
  ComponentStats& stats() { return stats_; }
  const ComponentStats& stats() const { return stats_; }

 private:
  const CompiledReward& reward_;
  NonFiniteOptions policy_;
  std::vector<double> out_;
  std::vector<NonFiniteCounts> counts_;
  ComponentStats stats_;
};

}  // namespace rv
