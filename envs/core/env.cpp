#include "envs/core/env.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "envs/schemas.h"

namespace rv::envs {

Space Space::box(std::size_t size, double lo, double hi) {
  return box(std::vector<double>(size, lo), std::vector<double>(size, hi));
}

Space Space::box(std::vector<double> lo, std::vector<double> hi) {
  Space s;
  s.kind = SpaceKind::Box;
  s.n = lo.size();
  s.low = std::move(lo);
  s.high = std::move(hi);
  return s;
}

Space Space::discrete(std::size_t choices) {
  Space s;
  s.kind = SpaceKind::Discrete;
  s.n = choices;
  return s;
}

std::string Space::describe() const {
  if (kind == SpaceKind::Discrete) return fmt::format("Discrete({})", n);
  bool uniform = true;
  for (std::size_t i = 1; i < n; ++i) uniform = uniform && low[i] == low[0] && high[i] == high[0];
  if (n > 0 && uniform) return fmt::format("Box({}, {}, {})", low[0], high[0], n);
  return fmt::format("Box({} values, per-value bounds)", n);
}

Env::Env(Space action_space, std::size_t observation_size, std::size_t variable_count)
    : observation_(observation_size, 0.0),
      variables_(variable_count, 0.0),
      action_space_(std::move(action_space)) {}

void Env::reset(uint64_t seed) {
  episode_step_ = 0;
  reward_ = 0.0;
  do_reset(seed);
  over_ = false;
}

StepResult Env::step(std::span<const double> action) {
  if (over_) {
    throw std::logic_error(fmt::format(
        "{}: step() called {}; call reset(seed) first", name(),
        episode_step_ == 0 ? "before reset()" : "after the episode ended"));
  }
  validate(action);
  ++episode_step_;
  ++total_steps_;
  StepResult r = do_step(action);
  over_ = r.done();
  return r;
}

StepResult Env::step_index(int index) {
  double a = index;
  return step(std::span<const double>(&a, 1));
}

void Env::validate(std::span<const double> action) const {
  const Space& s = action_space_;
  if (action.size() != s.action_size()) {
    throw std::invalid_argument(fmt::format("{}: action has {} values, the action space {} takes {}",
                                            name(), action.size(), s.describe(), s.action_size()));
  }
  for (std::size_t i = 0; i < action.size(); ++i) {
    if (!std::isfinite(action[i])) {
      throw std::invalid_argument(
          fmt::format("{}: action[{}] is {}, not a finite number", name(), i, action[i]));
    }
  }
  if (s.kind == SpaceKind::Discrete) {
    double a = action[0];
    if (a != std::floor(a) || a < 0 || a >= static_cast<double>(s.n)) {
      throw std::invalid_argument(fmt::format(
          "{}: action {} is not an index of {} (an integer in [0, {}))", name(), a, s.describe(), s.n));
    }
  }
}

void Env::check_schema(std::string_view env, std::span<const VariableDecl> decls) const {
  const Schema* schema = builtin_schemas().find(env);
  if (!schema) throw std::logic_error(fmt::format("no schema for environment `{}`", env));
  auto fail = [&](const std::string& what) {
    throw std::logic_error(fmt::format("environment `{}` does not match envs/{}/schema.toml: {}",
                                       env, env, what));
  };
  if (schema->variables.size() != decls.size()) {
    fail(fmt::format("{} variables declared by the environment, {} in the schema", decls.size(),
                     schema->variables.size()));
  }
  for (std::size_t i = 0; i < decls.size(); ++i) {
    const SchemaVariable& v = schema->variables[i];
    std::size_t size = v.type.is_vector() ? v.type.length : 1;
    if (v.name != decls[i].name || size != decls[i].size) {
      fail(fmt::format("variable {} is `{}` ({} slots) in the environment, `{}` ({} slots) in the schema",
                       i, decls[i].name, decls[i].size, v.name, size));
    }
  }
  if (schema->slot_count != variables_.size()) {
    fail(fmt::format("{} slots filled, {} in the schema", variables_.size(), schema->slot_count));
  }
}

}  // namespace rv::envs
