// The pendulum task folder's entry in the registry: the simulator, and a
// linear balance controller as its scripted policy (it keeps the pole up
// for the whole episode from the task's initial states).
#include <algorithm>
#include <memory>

#include "envs/core/task_code.h"
#include "envs/pendulum/pendulum_env.h"

namespace rv::envs {

TaskCode pendulum_task_code() {
  TaskCode code;
  code.name = "pendulum";
  code.make = [](std::shared_ptr<const TaskSpec> spec) -> std::unique_ptr<Env> {
    return std::make_unique<PendulumEnv>(std::move(spec));
  };
  code.scripted = [](const Env&, uint64_t) -> Policy {
    return [](std::span<const double> o) {
      double u = 2.0 * o[1] + 0.3 * o[3] + 0.05 * o[0] + 0.1 * o[2];
      return std::vector<double>{std::clamp(u, -3.0, 3.0)};
    };
  };
  return code;
}

}  // namespace rv::envs
