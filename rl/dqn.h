// Clipped double deep Q-learning with a dueling head and prioritized replay,
// as the paper trains the driving agent (appendix A.1.1, table 4).
//
// Two Q-networks A and B, each with a Polyak-averaged target. The bootstrap
// target takes the greedy action of the online network A at the next state
// and the smaller of the two targets' values for it (Fujimoto et al.'s
// clipped double Q); both networks regress on that target, weighted by the
// importance-sampling weights of prioritized replay, and the new priorities
// are the larger of the two absolute TD errors. Each network is dueling:
// a trunk, then a value stream and an advantage stream, combined as
// Q = V + A - mean(A). Exploration is epsilon-greedy with epsilon decaying
// geometrically from 1 to 0.01; an update runs every `train_every` steps.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "compiler/support/random.h"

namespace rv::rl {

struct DqnConfig {
  double learning_rate = 2.5e-4;     // Adam (table 4)
  double gamma = 0.99;               // discount
  double epsilon_start = 1.0;        // initial exploration rate
  double epsilon_min = 0.01;         // floor of the exploration rate
  double epsilon_decay = 1e-3;       // per environment step: eps <- max(min, eps * (1 - decay))
  std::size_t batch_size = 32;       // transitions per update
  double tau = 0.0075;               // Polyak factor of the targets
  std::size_t buffer_size = 50'000;  // replay capacity
  double per_alpha = 0.9;            // priority exponent
  double per_beta_start = 0.4;       // importance-sampling exponent, annealed to 1 over training
  std::size_t train_every = 5;       // environment steps between updates
  std::size_t learning_starts = 1000;  // environment steps before the first update
  int trunk = 256;                   // shared layer width
  int stream = 128;                  // width of each dueling stream
  double huber_delta = 1.0;          // TD errors beyond it are penalised linearly
};

struct DqnStats {
  double loss = 0, q_mean = 0, td_mean = 0, epsilon = 0, beta = 0;
};

class Dqn {
 public:
  Dqn(std::size_t obs_dim, std::size_t actions, DqnConfig config, uint64_t seed);
  ~Dqn();
  Dqn(const Dqn&) = delete;
  Dqn& operator=(const Dqn&) = delete;

  // Epsilon-greedy (or greedy when `deterministic`) action index.
  int act(std::span<const float> obs, bool deterministic, Rng& rng);
  // Q-values of online network A for one observation (for tests and logs).
  std::vector<float> q_values(std::span<const float> obs);
  void store(std::span<const float> obs, int action, float reward, std::span<const float> next_obs,
             bool terminated);
  // Called once per environment step: decays epsilon, and every
  // train_every steps (once learning has started) runs one update.
  // `progress` in [0, 1] anneals beta. Returns whether it updated. Throws
  // std::runtime_error on a non-finite loss.
  bool train(double progress, Rng& rng);
  double epsilon() const { return epsilon_; }
  const DqnStats& last_stats() const { return stats_; }
  std::size_t updates() const { return updates_; }
  void set_updates(std::size_t n) { updates_ = n; }  // when resuming
  std::size_t buffer_size() const;

  void save_policy(const std::string& path) const;
  // A warm start's re-fit: `updates` updates of both networks on the replay
  // as it is, before the first action. Returns the updates run (0 while the
  // replay holds less than a batch).
  std::size_t refit(std::size_t updates, Rng& rng);
  // The replay was filled with `transitions` inherited ones: updates start
  // at once instead of after learning_starts steps of this training.
  void inherit(std::size_t transitions);
  // The four networks alone (no optimiser, no replay), for a child.
  void save_weights(const std::string& dir) const;
  void load_weights(const std::string& dir);
  void save_checkpoint(const std::string& dir) const;
  void load_checkpoint(const std::string& dir);
  // For checkpoints of the trainer.
  void set_epsilon(double e) { epsilon_ = e; }
  std::size_t steps_seen() const { return steps_; }
  void set_steps_seen(std::size_t s) { steps_ = s; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  DqnStats stats_;
  double epsilon_;
  std::size_t updates_ = 0, steps_ = 0;
};

}  // namespace rv::rl
