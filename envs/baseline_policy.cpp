#include "envs/baseline_policy.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "compiler/support/random.h"

namespace rv::envs {

namespace {

Policy random_policy(const Env& env, uint64_t seed) {
  auto rng = std::make_shared<Rng>(seed);
  Space space = env.action_space();
  return [rng, space](std::span<const double>) {
    if (space.kind == SpaceKind::Discrete) return std::vector<double>{static_cast<double>(rng->below(space.n))};
    std::vector<double> a(space.n);
    for (std::size_t i = 0; i < space.n; ++i) a[i] = rng->uniform(space.low[i], space.high[i]);
    return a;
  };
}

Policy zero_policy(const Task& task, const Env& env) {
  const Space& space = env.action_space();
  std::vector<double> a(space.action_size(), 0.0);
  if (space.kind == SpaceKind::Discrete) a[0] = task.spec().actions.neutral;
  for (std::size_t i = 0; space.kind == SpaceKind::Box && i < a.size(); ++i) a[i] = std::clamp(0.0, space.low[i], space.high[i]);
  return [a](std::span<const double>) { return a; };
}

// policy.rv: the components are the actions (box), or the total is the choice (discrete).
Policy program_policy(const Task& task, const Env& env) {
  std::shared_ptr<CompiledReward> program = task.programs().policy;
  const Space space = env.action_space();
  const Env* e = &env;
  return [program, space, e](std::span<const double>) {
    std::vector<double> out(program->output_count());
    program->evaluate(e->variables().data(), out.data());
    if (space.kind == SpaceKind::Discrete) {
      double i = std::isfinite(out[0]) ? std::round(out[0]) : 0.0;
      return std::vector<double>{std::clamp(i, 0.0, static_cast<double>(space.n - 1))};
    }
    std::vector<double> a(out.begin() + 1, out.end());
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = std::isfinite(a[i]) ? std::clamp(a[i], space.low[i], space.high[i]) : 0.0;
    return a;
  };
}

}  // namespace

Policy make_baseline_policy(std::string_view kind, const Task& task, const Env& env, uint64_t seed) {
  if (kind == "random") return random_policy(env, seed);
  if (kind == "zero") return zero_policy(task, env);
  if (kind != "scripted") throw std::invalid_argument(fmt::format("unknown policy `{}` (random, zero or scripted)", kind));
  if (task.code() && task.code()->scripted) return task.code()->scripted(env, seed);
  if (!task.spec().policy_program.empty()) return program_policy(task, env);
  throw std::invalid_argument(fmt::format("{} has no scripted policy (try random or zero)", task.name()));
}

Policy make_baseline_policy(std::string_view kind, const Env& env, uint64_t seed) {
  const TaskSpec& s = env.spec();
  return make_baseline_policy(kind, *load_task(s.folder.empty() ? s.task.name : s.folder), env, seed);
}

}  // namespace rv::envs
