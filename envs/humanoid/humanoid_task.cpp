// The humanoid task folder's entry in the registry: the simulator (no
// scripted policy).
#include <memory>

#include "envs/core/task_code.h"
#include "envs/humanoid/humanoid_env.h"

namespace rv::envs {

TaskCode humanoid_task_code() {
  TaskCode code;
  code.name = "humanoid";
  code.make = [](std::shared_ptr<const TaskSpec> spec) -> std::unique_ptr<Env> {
    return std::make_unique<HumanoidEnv>(std::move(spec));
  };
  return code;
}

}  // namespace rv::envs
