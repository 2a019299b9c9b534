// Everything a training run is configured by, with the paper's settings as
// defaults, and the one table that maps configuration keys to fields (the
// project's configuration mechanism, compiler/support/config_table.h): TOML
// files (`revolvec train --config FILE`) and `--set key=value` overrides both
// go through it, so an unknown or mistyped key is an error that names the
// nearest valid key, never silently ignored.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "compiler/support/config_table.h"
#include "rl/dqn.h"
#include "rl/sac.h"
#include "runtime/nonfinite.h"

namespace rv::rl {

// Starting from a parent training's experience instead of from nothing
// (docs/evolution.md, "Warm-started children").
enum class WarmStart {
  None,           // a cold start, as in the paper
  Replay,         // the parents' transitions, relabelled with this program, fill the replay
  ReplayWeights,  // and the learner starts from the first parent's networks, its value re-fitted first
};
const char* warm_start_name(WarmStart w);

struct WarmStartConfig {
  WarmStart mode = WarmStart::None;  // what this training starts from (the parents are --warm-from DIR)
  uint64_t refit_updates = 1000;     // replay+weights: value updates on the relabelled replay before any policy update
  uint64_t keep_bytes = 0;           // at the end, keep the newest transitions up to this size for children (0: none)
  bool keep_weights = false;         // at the end, keep the networks for children
};

struct TrainConfig {
  std::string env;                  // environment; empty: the one the program names
  uint64_t steps = 100'000;         // environment steps of training
  uint64_t seed = 0;                // seeds the weights, exploration, replay sampling and episodes
  int threads = 1;                  // LibTorch intra-op threads (OpenBLAS follows)
  int eval_episodes = 10;           // episodes of the deterministic policy after training
  int record_episodes = 2;          // of those, saved as trajectories (eval_K.traj) for videos
  uint64_t checkpoint_every = 50'000;  // steps between checkpoints (taken at episode ends; 0: none)
  uint64_t log_every = 1000;        // steps between progress reports and curve rows
  uint64_t stats_every = 10;        // episodes between component-statistics checkpoints
  NonFiniteOptions nonfinite;       // what a NaN or infinite reward becomes
  SacConfig sac;                    // for Box action spaces
  DqnConfig dqn;                    // for Discrete action spaces
  WarmStartConfig warm_start;       // inheriting a parent's experience, and keeping it for children
  std::vector<std::string> warm_from;  // the parents' training directories (--warm-from; not a key)
};

using ConfigError = config::ConfigError;

const config::Table<TrainConfig>& train_config_table();

// Applies one `key=value` (e.g. "sac.batch_size=64", "nonfinite.policy=zero").
void set_config_value(TrainConfig& config, const std::string& assignment);
// Applies a TOML file: top-level keys and [sac], [dqn], [nonfinite] tables.
void load_config_file(TrainConfig& config, const std::string& path);
// Every key, for `revolvec train --help-config` and the docs.
std::vector<std::string> config_keys();
// `key = value` lines of every setting (for result files and checkpoint
// compatibility checks).
std::string describe_config(const TrainConfig& config);

}  // namespace rv::rl
