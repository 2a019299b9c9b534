// Soft Actor-Critic (Haarnoja et al. 2018), as the paper trains the MuJoCo
// tasks: Stable-Baselines3's defaults (appendix A.1.2). Twin critics with
// Polyak-averaged targets, a tanh-squashed Gaussian actor, automatic tuning
// of the entropy temperature, uniform replay, uniformly random actions until
// `learning_starts`, one gradient step per environment step.
//
// LibTorch stays inside sac.cpp; this header is cheap to include. All
// randomness comes from the caller's Rng (and torch's seed for the initial
// weights), so a run is reproducible and resumable.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "compiler/support/random.h"

namespace rv::rl {

struct SacConfig {
  double learning_rate = 3e-4;          // Adam, for the actor, both critics and the temperature
  std::size_t buffer_size = 1'000'000;  // replay capacity (transitions)
  std::size_t batch_size = 256;         // transitions per gradient step
  double gamma = 0.99;                  // discount
  double tau = 0.005;                   // Polyak factor of the target critics
  std::size_t learning_starts = 100;    // environment steps of random actions before learning
  std::size_t gradient_steps = 1;       // gradient steps per environment step
  std::vector<int> hidden = {256, 256}; // hidden layer widths of the actor and of each critic
  double initial_alpha = 1.0;           // starting entropy temperature
  bool auto_alpha = true;               // tune alpha towards the target entropy
  double target_entropy = 0.0;          // used when auto_alpha; 0 means -(action dimensions)
  double log_std_min = -20.0;           // clamp of the actor's log standard deviation
  double log_std_max = 2.0;
};

struct SacStats {
  double critic_loss = 0, actor_loss = 0, alpha = 0, alpha_loss = 0, q_mean = 0, entropy = 0;
};

class Sac {
 public:
  // `low`/`high`: the Box action bounds; actions are squashed to [-1, 1] and
  // scaled to them. `seed` seeds torch's initial weights.
  Sac(std::size_t obs_dim, std::vector<double> low, std::vector<double> high, SacConfig config,
      uint64_t seed);
  ~Sac();
  Sac(const Sac&) = delete;
  Sac& operator=(const Sac&) = delete;

  // The action to take (environment units). `deterministic`: tanh of the
  // mean; otherwise a sample. Uniformly random while the buffer holds fewer
  // than learning_starts transitions and `explore`.
  void act(std::span<const float> obs, std::span<double> action, bool deterministic, bool explore,
           Rng& rng);
  void store(std::span<const float> obs, std::span<const double> action, float reward,
             std::span<const float> next_obs, bool terminated);
  // Runs the configured gradient steps once learning has started; returns
  // whether it did. Throws std::runtime_error on a non-finite loss.
  bool train(Rng& rng);
  const SacStats& last_stats() const { return stats_; }
  std::size_t updates() const { return updates_; }
  void set_updates(std::size_t n) { updates_ = n; }  // when resuming
  std::size_t buffer_size() const;

  // A warm start's re-fit: `updates` gradient steps of the critics (and
  // their targets) on the replay as it is, the actor and the temperature
  // untouched. Returns the steps taken (0 while the replay holds less than
  // a batch).
  std::size_t refit_critics(std::size_t updates, Rng& rng);
  // The networks and the temperature alone (no optimiser, no replay): what
  // a child starting from this learner's weights loads.
  void save_weights(const std::string& dir) const;
  void load_weights(const std::string& dir);
  // Policy only (torch::save of the actor), for evaluation and the result.
  void save_policy(const std::string& path) const;
  // Everything needed to resume: networks, targets, optimisers, temperature,
  // replay buffer, counters.
  void save_checkpoint(const std::string& dir) const;
  void load_checkpoint(const std::string& dir);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  SacStats stats_;
  std::size_t updates_ = 0;
};

}  // namespace rv::rl
