// Policies that need no training, for baselines (what does a random policy
// score?), smoke tests, benchmarks and `revolvec rollout`: "random" (uniform
// over the action space, seeded), "zero" (Box: all zeros; Discrete: straight
// ahead without throttle for the driving tasks, index 0 otherwise) and
// "scripted" (the driving tasks' route-following driver, which reads the
// map and pose from `env` itself, so the policy is bound to that instance;
// the pendulum's linear balance controller; the other tasks have none).
#pragma once

#include <functional>
#include <span>
#include <string_view>
#include <vector>

#include "envs/core/env.h"

namespace rv::envs {

using Policy = std::function<std::vector<double>(std::span<const double> observation)>;

// Throws std::invalid_argument for an unknown kind, or "scripted" on a task
// without a scripted policy.
Policy make_baseline_policy(std::string_view kind, const Env& env, uint64_t seed);

}  // namespace rv::envs
