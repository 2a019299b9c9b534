// The door task folder's entry in the registry: the simulator.
#include <memory>

#include "envs/core/task_code.h"
#include "envs/door/door_env.h"

namespace rv::envs {

TaskCode door_task_code() {
  TaskCode code;
  code.name = "door";
  code.make = [](std::shared_ptr<const TaskSpec> spec) -> std::unique_ptr<Env> {
    return std::make_unique<DoorEnv>(std::move(spec));
  };
  return code;
}

}  // namespace rv::envs
