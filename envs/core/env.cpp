#include "envs/core/env.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>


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

Space stated_action_space(const TaskSpec& spec, std::size_t size) {
  const ActionSpec& a = spec.actions;
  std::size_t n = a.size > 0 ? static_cast<std::size_t>(a.size) : size;
  if (a.kind == "discrete") return Space::discrete(n);
  std::vector<double> lo(n), hi(n);
  for (std::size_t i = 0; i < n; ++i) {
    lo[i] = a.low.empty() ? -1.0 : a.low[std::min(i, a.low.size() - 1)];
    hi[i] = a.high.empty() ? 1.0 : a.high[std::min(i, a.high.size() - 1)];
  }
  return Space::box(std::move(lo), std::move(hi));
}

std::string Space::describe() const {
  if (kind == SpaceKind::Discrete) return fmt::format("Discrete({})", n);
  bool uniform = true;
  for (std::size_t i = 1; i < n; ++i) uniform = uniform && low[i] == low[0] && high[i] == high[0];
  if (n > 0 && uniform) return fmt::format("Box({}, {}, {})", low[0], high[0], n);
  return fmt::format("Box({} values, per-value bounds)", n);
}

Env::Env(std::shared_ptr<const TaskSpec> spec, Space action_space, std::size_t observation_size,
         std::size_t variable_count)
    : observation_(observation_size, 0.0),
      variables_(variable_count, 0.0),
      spec_(std::move(spec)),
      action_space_(std::move(action_space)) {
  if (!spec_ || !spec_->schema) throw std::logic_error("an environment needs its task's spec and schema");
  check_stated_actions();
}

// task.toml may state the action space the simulator has (a built-in's C++
// decides it); a statement that disagrees is a defect of the folder.
void Env::check_stated_actions() const {
  const ActionSpec& a = spec_->actions;
  bool discrete = action_space_.kind == SpaceKind::Discrete;
  auto mismatch = [&](const std::string& what) {
    return std::logic_error(fmt::format("{}: task.toml states {}, the simulator has {}", name(), what,
                                        action_space_.describe()));
  };
  if ((a.kind == "discrete") != discrete) throw mismatch("actions.kind = \"" + a.kind + "\"");
  if (a.size != 0 && static_cast<std::size_t>(a.size) != action_space_.n) {
    throw mismatch(fmt::format("actions.size = {}", a.size));
  }
  if (discrete) return;
  for (std::size_t i = 0; i < action_space_.n; ++i) {
    if (!a.low.empty() && a.low[std::min(i, a.low.size() - 1)] != action_space_.low[i]) throw mismatch("actions.low");
    if (!a.high.empty() && a.high[std::min(i, a.high.size() - 1)] != action_space_.high[i]) {
      throw mismatch("actions.high");
    }
  }
}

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

void Env::check_schema(std::span<const VariableDecl> decls) const {
  const Schema* schema = &*spec_->schema;
  auto fail = [&](const std::string& what) {
    throw std::logic_error(fmt::format("the simulator of `{}` does not match {}/schema.toml: {}", name(),
                                       spec_->shown, what));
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
