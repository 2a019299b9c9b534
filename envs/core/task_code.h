// What a built-in task folder's C++ brings (envs/<task>/<task>_task.cpp):
// its simulator and, when it has one, its scripted policy. The registry
// reaches each through one entry of a list generated from the task list in
// envs/CMakeLists.txt (the only place that names the built-in tasks), so no
// code outside a task's folder chooses anything by the task's name.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "envs/core/env.h"

namespace rv::envs {

using Policy = std::function<std::vector<double>(std::span<const double> observation)>;

struct TaskCode {
  std::string name;  // the task folder's (a variant reaches its base's through task.variant_of)
  std::function<std::unique_ptr<Env>(std::shared_ptr<const TaskSpec>)> make;
  // A policy that needs no training, bound to `env` (it may read the
  // simulator itself); empty when the task has none.
  std::function<Policy(const Env& env, uint64_t seed)> scripted;
};

// One per built-in task folder with C++ (generated: builtin_task_codes.cpp).
std::vector<TaskCode> builtin_task_codes();

}  // namespace rv::envs
