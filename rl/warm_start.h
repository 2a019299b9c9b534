// The files a training keeps for its children and reads from its parents
// (docs/evolution.md, "Warm-started children"): the names, and reading the
// parents' transitions into one log a child relabels (relabel.h).
//
// A parent's training directory holds, when the parent kept them:
//   transitions.bin   its newest transitions with their variable slots (transition_log.h)
//   weights/          its networks (Agent::save_weights)
#pragma once

#include <string>
#include <vector>

#include "rl/transition_log.h"

namespace rv::rl {

inline constexpr const char* kTransitionsFile = "transitions.bin";
inline constexpr const char* kWeightsDir = "weights";

// What a child's training expects of the logs it inherits.
struct LogShape {
  std::string task;
  std::size_t obs_dim = 0, act_dim = 0, slots = 0;
};

// The parents' logs, checked against `shape` (the same task, observation,
// action and slot counts), merged into at most `capacity` transitions
// (merge_logs). Throws, naming the parent directory, when a log is missing,
// damaged or of another task.
TransitionLog inherited_transitions(const std::vector<std::string>& parents, const LogShape& shape,
                                    std::size_t capacity);

}  // namespace rv::rl
