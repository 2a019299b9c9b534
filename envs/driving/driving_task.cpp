// The driving task folder's entry in the registry: the simulator, and the
// route-following driver as its scripted policy (for `loop` too, which is a
// variant of this task).
#include <memory>

#include "envs/core/task_code.h"
#include "envs/driving/driving_env.h"
#include "envs/driving/scripted_driver.h"

namespace rv::envs {

TaskCode driving_task_code() {
  TaskCode code;
  code.name = "driving";
  code.make = [](std::shared_ptr<const TaskSpec> spec) -> std::unique_ptr<Env> {
    return std::make_unique<driving::DrivingEnv>(std::move(spec));
  };
  code.scripted = [](const Env& env, uint64_t seed) -> Policy {
    // The driver reads the map and the car's pose from the simulator itself;
    // `env` is this code's own simulator.
    auto driver = std::make_shared<driving::RouteDriver>(seed);
    const auto* sim = &static_cast<const driving::DrivingEnv&>(env);
    return [driver, sim](std::span<const double>) { return std::vector<double>{static_cast<double>(driver->act(*sim))}; };
  };
  return code;
}

}  // namespace rv::envs
