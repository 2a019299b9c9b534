// The abstract task environment every trainer, recorder and renderer uses.
//
// An environment simulates one task (envs/core/task_spec.h: it is made from
// the task's spec and answers to its name). It is deterministic: reset(seed) starts an episode,
// step(action) advances it by one control step. After each call it exposes
// two flat arrays: the policy's observation and the reward-visible variables
// of its schema (envs/<name>/schema.toml, slot order, one f64 per slot), so a
// compiled reward program can be evaluated on them without any copying. It
// also computes its own reference reward and the state a renderer needs to
// redraw the scene. Instances are independent: one per worker thread.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "envs/core/task_spec.h"

namespace rv::envs {

enum class SpaceKind { Box, Discrete };

// An action space: Box(low, high) of `size` values, or Discrete(n), whose
// action is one value holding an integer index in [0, n).
struct Space {
  SpaceKind kind = SpaceKind::Box;
  std::size_t n = 0;  // Box: number of values; Discrete: number of choices
  std::vector<double> low, high;

  static Space box(std::size_t size, double low, double high);
  static Space box(std::vector<double> low, std::vector<double> high);
  static Space discrete(std::size_t choices);

  // Values a step takes: n for Box, 1 for Discrete.
  std::size_t action_size() const { return kind == SpaceKind::Box ? n : 1; }
  // "Box(-0.4, 0.4, 17)" or "Discrete(66)".
  std::string describe() const;
};

// The action space task.toml states: Discrete(size) or Box(size) with the
// stated bounds (one for all values or one per value; [-1, 1] unstated).
// `size` overrides a size the file leaves to the simulator (0).
Space stated_action_space(const TaskSpec& spec, std::size_t size = 0);

struct StepResult {
  bool terminated = false;  // the task ended (fall, collision, success)
  bool truncated = false;   // the time limit was reached
  bool done() const { return terminated || truncated; }
};

// One reward-visible variable as an environment fills it: name and slot count.
struct VariableDecl {
  std::string name;
  std::size_t size;
};

class Env {
 public:
  virtual ~Env() = default;
  Env(const Env&) = delete;
  Env& operator=(const Env&) = delete;

  // The task's name (the schema it fills).
  std::string_view name() const { return spec_->task.name; }
  const TaskSpec& spec() const { return *spec_; }
  const std::shared_ptr<const TaskSpec>& spec_pointer() const { return spec_; }
  const Space& action_space() const { return action_space_; }
  std::size_t observation_size() const { return observation_.size(); }
  std::size_t variable_count() const { return variables_.size(); }

  // Starts an episode; the same seed gives the same episode, bit for bit.
  void reset(uint64_t seed);
  // Advances one control step. Throws std::invalid_argument on an action of
  // the wrong size, a non-finite value, or (Discrete) a non-integer or an
  // index out of range, and std::logic_error when the episode is over.
  StepResult step(std::span<const double> action);
  // Discrete convenience: step({index}).
  StepResult step_index(int index);

  // Both arrays keep their size and address for the instance's lifetime, so
  // a compiled reward (or a batch of them) may hold the pointer.
  std::span<const double> observation() const { return observation_; }
  std::span<const double> variables() const { return variables_; }
  // The environment's own reward for the last step (0 after reset).
  double reward() const { return reward_; }
  // The paper's expert reward (envs/<name>/expert.rv) on the current variables.
  virtual double expert_reward() const = 0;
  // Simulated seconds per step (videos play at this pace).
  virtual double step_seconds() const = 0;

  int episode_step() const { return episode_step_; }
  bool episode_over() const { return over_; }
  // Steps since the instance was created (driving exposes it as a variable);
  // a replay sets it to the recorded value before reset.
  uint64_t total_steps() const { return total_steps_; }
  void set_total_steps(uint64_t steps) { total_steps_ = steps; }

  // What a renderer needs: `scene` is fixed for an episode (parked cars, the
  // door frame's position), `state` changes every step (qpos, car poses).
  virtual std::span<const double> scene() const = 0;
  virtual std::span<const double> state() const = 0;
  // Restores a recorded scene and state for drawing (not for simulating).
  virtual void restore_for_render(std::span<const double> scene, std::span<const double> state) = 0;

 protected:
  Env(std::shared_ptr<const TaskSpec> spec, Space action_space, std::size_t observation_size,
      std::size_t variable_count);

  virtual void do_reset(uint64_t seed) = 0;
  // `action` is validated (Discrete: one integral value in range).
  virtual StepResult do_step(std::span<const double> action) = 0;

  // Throws std::logic_error unless `decls` match the task's schema in name,
  // order and size, and the variable array has the schema's slot count.
  void check_schema(std::span<const VariableDecl> decls) const;

  std::vector<double> observation_;
  std::vector<double> variables_;
  double reward_ = 0.0;

 private:
  void validate(std::span<const double> action) const;
  void check_stated_actions() const;

  std::shared_ptr<const TaskSpec> spec_;
  Space action_space_;
  int episode_step_ = 0;
  uint64_t total_steps_ = 0;
  bool over_ = true;
};

}  // namespace rv::envs
