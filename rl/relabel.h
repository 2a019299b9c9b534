// Recomputing the rewards of inherited transitions with a child's program:
// the step that lets a warm-started child learn from its parent's
// experience although the parent's rewards were another program's.
//
// The stored variable slots go through the program's batched entry
// (CompiledReward::evaluate_batch) a chunk at a time, so memory stays
// bounded by the chunk and not by the log, and the non-finite policy of the
// training applies to every total exactly as it does online: `error` stops
// the training naming the transition, `bound` and `zero` replace and count.
#pragma once

#include <cstdint>
#include <vector>

#include "rl/transition_log.h"
#include "runtime/jit/compiled_reward.h"
#include "runtime/nonfinite.h"

namespace rv::rl {

struct Relabelled {
  std::vector<double> totals;  // one per transition of the log, oldest first, after the policy
  uint64_t replaced = 0;       // outputs the policy replaced (total and components)
  double seconds = 0;          // wall time of the recomputation
};

// Transitions per batched call.
inline constexpr std::size_t kRelabelChunk = 4096;

// The program's total for every transition of `log`. Throws NonFiniteReward
// under the `error` policy, and std::invalid_argument when the program reads
// another number of slots than the log holds.
Relabelled relabel(const TransitionLog& log, const CompiledReward& reward, const NonFiniteOptions& policy,
                   std::size_t chunk = kRelabelChunk);

}  // namespace rv::rl
