#include "rl/train_config.h"

namespace rv::rl {

namespace {

using namespace rv::config;
using C = TrainConfig;

#define FIELD RV_CONFIG_FIELD

constexpr int64_t kBig = INT64_MAX;

std::vector<KeySpec> run_keys() {
  return {
      string<C>(FIELD(env), "environment (empty: the one the program names)", may_be_empty()),
      integer<C>(FIELD(steps), 1, kBig, "environment steps of training"),
      integer<C>(FIELD(seed), 0, kBig, "seeds the weights, exploration, replay sampling and episodes"),
      integer<C>(FIELD(threads), 1, 4096, "LibTorch intra-op threads (OpenBLAS follows)"),
      integer<C>(FIELD(eval_episodes), 0, 100000, "episodes of the deterministic policy after training"),
      integer<C>(FIELD(record_episodes), 0, 100000, "of those, saved as trajectories for videos"),
      integer<C>(FIELD(checkpoint_every), 0, kBig, "steps between checkpoints (0: none)"),
      integer<C>(FIELD(log_every), 0, kBig, "steps between progress reports and curve rows"),
      integer<C>(FIELD(stats_every), 1, kBig, "episodes between component-statistics checkpoints"),
      choice<C>(FIELD(nonfinite.policy),
                {{to_string(NonFinitePolicy::Error), NonFinitePolicy::Error},
                 {to_string(NonFinitePolicy::Bound), NonFinitePolicy::Bound},
                 {to_string(NonFinitePolicy::Zero), NonFinitePolicy::Zero}},
                "what a NaN or infinite reward becomes"),
      number<C>(FIELD(nonfinite.bound), 0, HUGE_VAL, "the bound of the `bound` policy"),
  };
}

std::vector<KeySpec> sac_keys() {
  return {
      number<C>(FIELD(sac.learning_rate), 0, 1, "Adam, for the actor, both critics and the temperature"),
      integer<C>(FIELD(sac.buffer_size), 1, kBig, "replay capacity (transitions)"),
      integer<C>(FIELD(sac.batch_size), 1, 1 << 20, "transitions per gradient step"),
      number<C>(FIELD(sac.gamma), 0, 1, "discount"),
      number<C>(FIELD(sac.tau), 0, 1, "Polyak factor of the target critics"),
      integer<C>(FIELD(sac.learning_starts), 0, kBig, "environment steps of random actions before learning"),
      integer<C>(FIELD(sac.gradient_steps), 0, 1 << 20, "gradient steps per environment step"),
      widths<C>(FIELD(sac.hidden), "hidden layer widths of the actor and of each critic"),
      number<C>(FIELD(sac.initial_alpha), 0, 1e6, "starting entropy temperature"),
      boolean<C>(FIELD(sac.auto_alpha), "tune alpha towards the target entropy"),
      number<C>(FIELD(sac.target_entropy), -1e6, 1e6, "used when auto_alpha; 0 means -(action dimensions)"),
  };
}

std::vector<KeySpec> dqn_keys() {
  return {
      number<C>(FIELD(dqn.learning_rate), 0, 1, "Adam (table 4)"),
      number<C>(FIELD(dqn.gamma), 0, 1, "discount"),
      number<C>(FIELD(dqn.epsilon_start), 0, 1, "initial exploration rate"),
      number<C>(FIELD(dqn.epsilon_min), 0, 1, "floor of the exploration rate"),
      number<C>(FIELD(dqn.epsilon_decay), 0, 1, "per environment step: eps <- max(min, eps * (1 - decay))"),
      integer<C>(FIELD(dqn.batch_size), 1, 1 << 20, "transitions per update"),
      number<C>(FIELD(dqn.tau), 0, 1, "Polyak factor of the targets"),
      integer<C>(FIELD(dqn.buffer_size), 1, kBig, "replay capacity"),
      number<C>(FIELD(dqn.per_alpha), 0, 10, "priority exponent"),
      number<C>(FIELD(dqn.per_beta_start), 0, 1, "importance-sampling exponent, annealed to 1 over training"),
      integer<C>(FIELD(dqn.train_every), 1, kBig, "environment steps between updates"),
      integer<C>(FIELD(dqn.learning_starts), 0, kBig, "environment steps before the first update"),
      integer<C>(FIELD(dqn.trunk), 1, 1 << 20, "shared layer width"),
      integer<C>(FIELD(dqn.stream), 1, 1 << 20, "width of each dueling stream"),
      number<C>(FIELD(dqn.huber_delta), 0, 1e9, "TD errors beyond it are penalised linearly"),
  };
}

std::vector<KeySpec> warm_start_keys() {
  return {
      choice<C>(FIELD(warm_start.mode),
                {{warm_start_name(WarmStart::None), WarmStart::None},
                 {warm_start_name(WarmStart::Replay), WarmStart::Replay},
                 {warm_start_name(WarmStart::ReplayWeights), WarmStart::ReplayWeights}},
                "what this training starts from: none, the parents' relabelled replay, or that and their networks"),
      integer<C>(FIELD(warm_start.refit_updates), 0, kBig,
                 "replay+weights: value updates on the relabelled replay before any policy update"),
      integer<C>(FIELD(warm_start.keep_bytes), 0, kBig,
                 "keep the newest transitions up to this size for children (transitions.bin; 0: none)"),
      boolean<C>(FIELD(warm_start.keep_weights), "keep the networks for children (weights/)"),
  };
}

#undef FIELD

}  // namespace

const char* warm_start_name(WarmStart w) {
  switch (w) {
    case WarmStart::None: return "none";
    case WarmStart::Replay: return "replay";
    case WarmStart::ReplayWeights: return "replay+weights";
  }
  return "?";
}

const Table<TrainConfig>& train_config_table() {
  static const Table<TrainConfig> table = [] {
    std::vector<KeySpec> keys;
    for (auto part : {run_keys, sac_keys, dqn_keys, warm_start_keys}) {
      for (KeySpec& k : part()) keys.push_back(std::move(k));
    }
    return Table<TrainConfig>(std::move(keys));
  }();
  return table;
}

void set_config_value(TrainConfig& config, const std::string& assignment) {
  train_config_table().set(config, assignment);
}

void load_config_file(TrainConfig& config, const std::string& path) { train_config_table().read_file(config, path); }

std::string describe_config(const TrainConfig& c) {
  // Keys that change only how a run reports, not what it computes, stay out:
  // a run resumed with another logging interval is still the same run.
  return train_config_table().describe(c, {"log_every", "checkpoint_every"});
}

std::vector<std::string> config_keys() { return train_config_table().names(); }

}  // namespace rv::rl
