// The trainer's view of a learning algorithm: act, store, train, save. SAC
// serves Box action spaces and DQN Discrete ones (as in the paper: SAC on
// the MuJoCo tasks, DQN on driving); the adapters live in agent.cpp so the
// training loop never branches on the algorithm.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "compiler/support/random.h"
#include "envs/core/env.h"
#include "rl/dqn.h"
#include "rl/sac.h"

namespace rv::rl {

class Agent {
 public:
  virtual ~Agent() = default;
  virtual const char* name() const = 0;
  // Writes an action for the environment (Discrete: one value, the index).
  virtual void act(std::span<const float> obs, std::span<double> action, bool deterministic,
                   Rng& rng) = 0;
  virtual void store(std::span<const float> obs, std::span<const double> action, float reward,
                     std::span<const float> next_obs, bool terminated) = 0;
  // One environment step's worth of learning; `progress` in [0, 1].
  virtual bool train(double progress, Rng& rng) = 0;
  virtual std::size_t updates() const = 0;
  virtual std::size_t replay_capacity() const = 0;
  // The latest learner statistics as (name, value) pairs, for the curve.
  virtual std::vector<std::pair<std::string, double>> stats() const = 0;
  virtual void save_policy(const std::string& path) const = 0;
  virtual void save_checkpoint(const std::string& dir) const = 0;
  virtual void load_checkpoint(const std::string& dir) = 0;
  // Warm start (docs/evolution.md, "Warm-started children"). `inherit`:
  // the replay now holds `transitions` inherited ones, so learning may
  // start at once. `refit`: `updates` value-function updates on the replay
  // before any policy update (SAC: the critics alone; DQN: the Q-networks,
  // which are its policy). Returns the updates run.
  virtual void inherit(std::size_t transitions) = 0;
  virtual std::size_t refit(std::size_t updates, Rng& rng) = 0;
  // The networks alone, without optimiser state or replay.
  virtual void save_weights(const std::string& dir) const = 0;
  virtual void load_weights(const std::string& dir) = 0;
  // Scalars outside the networks that a checkpoint must carry (DQN's epsilon).
  virtual std::vector<double> extra_state() const { return {}; }
  virtual void set_extra_state(const std::vector<double>&) {}
};

// LibTorch's (and so OpenBLAS's) intra-op threads.
void set_torch_threads(int threads);
// GFLOP/s of a 256x393x256 float matmul through LibTorch: about 2 with
// Debian's reference BLAS, 20 and more with OpenBLAS. The trainer warns
// below kSlowBlasGflops.
double measure_matmul_gflops();
inline constexpr double kSlowBlasGflops = 6.0;

std::unique_ptr<Agent> make_agent(const envs::Space& space, std::size_t obs_dim,
                                  const SacConfig& sac, const DqnConfig& dqn, uint64_t seed);

}  // namespace rv::rl
