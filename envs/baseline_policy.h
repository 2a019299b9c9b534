// Policies that need no training, for baselines (what does a random policy
// score?), smoke tests, benchmarks and `revolvec rollout`: "random" (uniform
// over the action space, seeded), "zero" (a box's zeros clipped into its
// bounds; a discrete space's actions.neutral choice) and "scripted" (the
// task's own: its folder's C++, such as the driving tasks' route-following
// driver, or its policy.rv, a program whose components are the actions).
#pragma once

#include <cstdint>
#include <string_view>

#include "envs/core/task_code.h"
#include "envs/registry.h"

namespace rv::envs {

// Throws std::invalid_argument for an unknown kind, or "scripted" on a task
// without a scripted policy. The policy is bound to `env`, which must be
// `task`'s.
Policy make_baseline_policy(std::string_view kind, const Task& task, const Env& env, uint64_t seed);
// The same for `env`'s own task.
Policy make_baseline_policy(std::string_view kind, const Env& env, uint64_t seed);

}  // namespace rv::envs
