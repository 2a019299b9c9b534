#include "rl/agent.h"

#include <cmath>
#include <stdexcept>

namespace rv::rl {

namespace {

class SacAgent : public Agent {
 public:
  SacAgent(const envs::Space& space, std::size_t obs_dim, const SacConfig& c, uint64_t seed)
      : sac_(obs_dim, space.low, space.high, c, seed), capacity_(c.buffer_size) {}
  const char* name() const override { return "sac"; }
  void act(std::span<const float> obs, std::span<double> action, bool deterministic, Rng& rng) override {
    sac_.act(obs, action, deterministic, !deterministic, rng);
  }
  void store(std::span<const float> obs, std::span<const double> action, float reward,
             std::span<const float> next_obs, bool terminated) override {
    sac_.store(obs, action, reward, next_obs, terminated);
  }
  bool train(double, Rng& rng) override { return sac_.train(rng); }
  std::size_t updates() const override { return sac_.updates(); }
  std::size_t replay_capacity() const override { return capacity_; }
  std::vector<std::pair<std::string, double>> stats() const override {
    const SacStats& s = sac_.last_stats();
    return {{"critic_loss", s.critic_loss}, {"actor_loss", s.actor_loss}, {"alpha", s.alpha},
            {"q_mean", s.q_mean}, {"entropy", s.entropy}};
  }
  void save_policy(const std::string& path) const override { sac_.save_policy(path); }
  void inherit(std::size_t) override {}  // SAC starts learning once its replay holds enough
  std::size_t refit(std::size_t updates, Rng& rng) override { return sac_.refit_critics(updates, rng); }
  void save_weights(const std::string& dir) const override { sac_.save_weights(dir); }
  void load_weights(const std::string& dir) override { sac_.load_weights(dir); }
  void save_checkpoint(const std::string& dir) const override { sac_.save_checkpoint(dir); }
  void load_checkpoint(const std::string& dir) override { sac_.load_checkpoint(dir); }
  std::vector<double> extra_state() const override { return {static_cast<double>(sac_.updates())}; }
  void set_extra_state(const std::vector<double>& s) override {
    if (s.size() != 1) throw std::runtime_error("checkpoint: SAC state of the wrong size");
    sac_.set_updates(static_cast<std::size_t>(s[0]));
  }

 private:
  Sac sac_;
  std::size_t capacity_;
};

class DqnAgent : public Agent {
 public:
  DqnAgent(const envs::Space& space, std::size_t obs_dim, const DqnConfig& c, uint64_t seed)
      : dqn_(obs_dim, space.n, c, seed), capacity_(c.buffer_size) {}
  const char* name() const override { return "dqn"; }
  void act(std::span<const float> obs, std::span<double> action, bool deterministic, Rng& rng) override {
    action[0] = dqn_.act(obs, deterministic, rng);
  }
  void store(std::span<const float> obs, std::span<const double> action, float reward,
             std::span<const float> next_obs, bool terminated) override {
    dqn_.store(obs, static_cast<int>(std::lround(action[0])), reward, next_obs, terminated);
  }
  bool train(double progress, Rng& rng) override { return dqn_.train(progress, rng); }
  std::size_t updates() const override { return dqn_.updates(); }
  std::size_t replay_capacity() const override { return capacity_; }
  std::vector<std::pair<std::string, double>> stats() const override {
    const DqnStats& s = dqn_.last_stats();
    return {{"loss", s.loss}, {"q_mean", s.q_mean}, {"td_mean", s.td_mean},
            {"epsilon", dqn_.epsilon()}, {"beta", s.beta}};
  }
  void save_policy(const std::string& path) const override { dqn_.save_policy(path); }
  void inherit(std::size_t transitions) override { dqn_.inherit(transitions); }
  std::size_t refit(std::size_t updates, Rng& rng) override { return dqn_.refit(updates, rng); }
  void save_weights(const std::string& dir) const override { dqn_.save_weights(dir); }
  void load_weights(const std::string& dir) override { dqn_.load_weights(dir); }
  void save_checkpoint(const std::string& dir) const override { dqn_.save_checkpoint(dir); }
  void load_checkpoint(const std::string& dir) override { dqn_.load_checkpoint(dir); }
  std::vector<double> extra_state() const override {
    return {dqn_.epsilon(), static_cast<double>(dqn_.steps_seen()), static_cast<double>(dqn_.updates())};
  }
  void set_extra_state(const std::vector<double>& s) override {
    if (s.size() != 3) throw std::runtime_error("checkpoint: DQN state of the wrong size");
    dqn_.set_epsilon(s[0]);
    dqn_.set_steps_seen(static_cast<std::size_t>(s[1]));
    dqn_.set_updates(static_cast<std::size_t>(s[2]));
  }

 private:
  Dqn dqn_;
  std::size_t capacity_;
};

}  // namespace

std::unique_ptr<Agent> make_agent(const envs::Space& space, std::size_t obs_dim,
                                  const SacConfig& sac, const DqnConfig& dqn, uint64_t seed) {
  if (space.kind == envs::SpaceKind::Box) return std::make_unique<SacAgent>(space, obs_dim, sac, seed);
  return std::make_unique<DqnAgent>(space, obs_dim, dqn, seed);
}

}  // namespace rv::rl
