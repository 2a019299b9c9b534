#include "envs/core/baseline_policy.h"

#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "envs/core/rng.h"
#include "envs/driving/driving_env.h"
#include "envs/driving/scripted_driver.h"

namespace rv::envs {

namespace {

bool is_driving(const Env& env) { return env.name() == "driving" || env.name() == "loop"; }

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

}  // namespace

Policy make_baseline_policy(std::string_view kind, const Env& env, uint64_t seed) {
  if (kind == "random") return random_policy(env, seed);
  if (kind == "zero") {
    std::vector<double> a(env.action_space().action_size(), 0.0);
    if (is_driving(env)) a[0] = 16;  // steer 0, throttle off
    return [a](std::span<const double>) { return a; };
  }
  if (kind == "scripted" && is_driving(env)) {
    // the route driver reads the map and the car's pose from the environment itself
    auto driver = std::make_shared<driving::RouteDriver>(seed);
    const auto* sim = static_cast<const driving::DrivingEnv*>(&env);
    return [driver, sim](std::span<const double>) {
      return std::vector<double>{static_cast<double>(driver->act(*sim))};
    };
  }
  if (kind == "scripted" && env.name() == "pendulum") {
    return [](std::span<const double> o) {
      double u = 2.0 * o[1] + 0.3 * o[3] + 0.05 * o[0] + 0.1 * o[2];
      return std::vector<double>{std::clamp(u, -3.0, 3.0)};
    };
  }
  if (kind == "scripted") {
    throw std::invalid_argument(fmt::format("{} has no scripted policy (try random or zero)", env.name()));
  }
  throw std::invalid_argument(fmt::format("unknown policy `{}` (random, zero or scripted)", kind));
}

}  // namespace rv::envs
