// Recorded rollouts: what the feedback videos, the reward statistics and the
// replay check need from an episode, in a compact versioned file.
//
// A trajectory holds the environment name, the seed and the step counter at
// reset (enough to re-simulate it), the per-episode scene, and per record
// (the reset, then every step) the action, the environment's reward, the
// termination flags, the schema variables (f64, so reward programs can be
// re-evaluated exactly) and the render state (f32: qpos or car poses).
//
// File layout (little-endian): "RVTRAJ\0\0", u32 version (1), u32 length of
// a JSON header, the header (env, seed, total_steps, sizes, scene, records),
// then `records` records of
//   f64 action[action_size], f64 reward, u8 flags, f64 variables[n], f32 state[m].
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "envs/core/env.h"

namespace rv::envs {

struct Trajectory {
  static constexpr uint32_t kVersion = 1;

  std::string env;          // the task's name
  std::string task_folder;  // a folder task's path ("" for a built-in): where to find it again
  uint64_t seed = 0;
  uint64_t total_steps = 0;  // the environment's step counter before reset
  std::size_t action_size = 0, variable_count = 0, state_size = 0;
  std::vector<double> scene;
  // Flat per-record arrays; record 0 is the state after reset (action 0).
  std::vector<double> actions, rewards, variables;
  std::vector<float> states;
  std::vector<uint8_t> flags;  // bit 0 terminated, bit 1 truncated

  // What finds the task again (envs/registry.h load_task): the folder, else the name.
  const std::string& task_reference() const { return task_folder.empty() ? env : task_folder; }
  std::size_t records() const { return rewards.size(); }
  std::size_t steps() const { return records() == 0 ? 0 : records() - 1; }
  std::span<const double> action(std::size_t r) const;
  std::span<const double> variables_at(std::size_t r) const;
  std::vector<double> state_at(std::size_t r) const;
  StepResult result(std::size_t r) const;

  // Starts a recording at `env`'s state right after reset(seed).
  static Trajectory begin(const Env& e, uint64_t seed, uint64_t total_steps_before_reset);
  // Appends the state after a step with `action`.
  void record(const Env& e, std::span<const double> action, StepResult result);
};

// Throws std::runtime_error naming the path on I/O errors, a wrong magic,
// an unknown version, a malformed header or a truncated file.
void save_trajectory(const Trajectory& t, const std::string& path);
Trajectory load_trajectory(const std::string& path);

// Re-simulates `t` in `fresh`, a new environment of its task, and compares
// every record bit for bit. Returns the index of the first record that
// differs, or -1 when the replay is identical.
long replay_mismatch(const Trajectory& t, Env& fresh);

// Runs one episode of `env` from `seed` with `policy` (called with the
// observation, returning an action) and records it.
template <typename Policy>
Trajectory record_episode(Env& env, uint64_t seed, Policy&& policy, int max_steps = 1 << 30) {
  uint64_t before = env.total_steps();
  env.reset(seed);
  Trajectory t = Trajectory::begin(env, seed, before);
  for (int i = 0; i < max_steps && !env.episode_over(); ++i) {
    std::vector<double> a = policy(env.observation());
    StepResult r = env.step(a);
    t.record(env, a, r);
  }
  return t;
}

}  // namespace rv::envs
