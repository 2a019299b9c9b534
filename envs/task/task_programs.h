// The reward-language parts of a task, checked and compiled: the per-step
// fitness value, the success and termination conditions, the aspect
// measures, the environment's own reward and the scripted policy.
//
// Fitness, success and termination see the episode variables besides the
// task's (episode_schema): `episode_step` (int, 1 on the first step),
// `time` (float, simulated seconds), `terminated` and `truncated` (bool:
// this step ended the episode, early or at the step limit; termination
// itself is decided without them). An expression written in task.toml is
// checked as the one line of a small program over exactly the variables it
// names, and its diagnostics are moved back to its place in task.toml, so a
// user's fitness gets the same messages as a reward, at the right line.
#pragma once

#include <memory>
#include <optional>

#include "compiler/checked/checked.h"
#include "compiler/diagnostics/diagnostic.h"
#include "compiler/schema/schema.h"
#include "envs/core/task_spec.h"
#include "runtime/jit/compiled_reward.h"

namespace rv::envs {

// The episode variables, in their slot order after the task's variables.
inline constexpr const char* kEpisodeVariables[] = {"episode_step", "time", "terminated", "truncated"};

// The task's schema with the four episode variables appended.
Schema episode_schema(const Schema& task);

// The programs as checked (the front end's output), before compiling.
struct CheckedTaskPrograms {
  std::optional<checked::Program> fitness, success, terminate, aspects, expert, env_reward, policy;
};

struct TaskPrograms {
  std::shared_ptr<CompiledReward> fitness;     // total: the per-step fitness value (episode slots)
  std::shared_ptr<CompiledReward> success;     // total 1 or 0 (episode slots); null when no success_when
  std::shared_ptr<CompiledReward> terminate;   // total 1 or 0 (episode slots); null when no terminate_when
  std::shared_ptr<CompiledReward> aspects;     // task slots; null without aspects
  std::shared_ptr<CompiledReward> expert;      // task slots: expert.rv
  std::shared_ptr<CompiledReward> env_reward;  // task slots: env_reward.rv, else the expert reward
  std::shared_ptr<CompiledReward> policy;      // task slots: the actions as components; null without policy.rv
};

// Checks every program and expression of `spec` (RV5005 for one that checks
// but does not fit its place: a component aspects.rv lacks, a policy with
// the wrong number of actions); nullopt when there were errors.
std::optional<CheckedTaskPrograms> check_task_programs(const TaskSpec& spec, Diagnostics& diags);

// JIT-compiles checked programs (a few milliseconds each, so a task's are
// compiled when first needed, not when it is read).
TaskPrograms compile_task_programs(const CheckedTaskPrograms& checked);

}  // namespace rv::envs
