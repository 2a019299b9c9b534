// The door task folder's entry in the registry: the simulator, and the
// scripted opener (door_opener.h) as its scripted policy.
#include <memory>

#include "envs/core/task_code.h"
#include "envs/door/door_env.h"
#include "envs/door/door_opener.h"

namespace rv::envs {

TaskCode door_task_code() {
  TaskCode code;
  code.name = "door";
  code.make = [](std::shared_ptr<const TaskSpec> spec) -> std::unique_ptr<Env> {
    return std::make_unique<DoorEnv>(std::move(spec));
  };
  // The opener reads the simulator itself; `env` is this code's own DoorEnv.
  code.scripted = [](const Env& env, uint64_t) -> Policy {
    return make_door_opener(dynamic_cast<const DoorEnv&>(env));
  };
  return code;
}

}  // namespace rv::envs
