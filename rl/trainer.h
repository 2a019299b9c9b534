// The training loop that judges a reward program: how one individual of the
// evolution is turned into a fitness.
//
// Every environment step, the compiled program is evaluated on the
// environment's variables and its total (after the non-finite policy) is
// what the learner optimises; the environment's own reward is only logged.
// The program's component statistics are accumulated for the LLM's feedback.
// After training, the deterministic policy is evaluated with the
// environment's fitness function (the paper's Eq. 2-4), some evaluation
// episodes are recorded as trajectories (for videos), and one result file
// sums the run up. The run checkpoints at episode ends, so a killed training
// resumes where its last checkpoint left it.
//
// Output directory:
//   result.json   fitness, evaluation, component statistics, speed, counters
//   curve.csv     one row per log interval
//   policy.pt     the trained actor (SAC) or Q-network (DQN), torch::save
//   eval_K.traj   recorded evaluation episodes
//   checkpoint/   what a resumed run needs (removed when the run finishes)
#pragma once

#include <functional>
#include <string>

#include "compiler/checked/checked.h"
#include "rl/train_config.h"

namespace rv::rl {

struct TrainProgress {
  uint64_t step = 0, total = 0, episodes = 0;
  double steps_per_second = 0;
  double recent_return = 0;  // mean program return of the last 10 episodes
  double recent_fitness = 0;  // mean fitness of the last 10 training episodes
  double eta_seconds = 0;
};

struct TrainOutcome {
  bool ok = false;
  std::string error;  // when !ok
  double fitness = 0;
  bool resumed = false;
};

// Trains on `program` (checked against the environment's schema) and writes
// the run's files into `out_dir`, resuming from out_dir/checkpoint when it
// holds a checkpoint of the same program and configuration. `report` is
// called every config.log_every steps. Failures (a non-finite loss, a
// reward that the `error` policy rejects, I/O errors) return !ok with the
// message, after writing result.json with "status": "failed".
TrainOutcome train(const checked::Program& program, const std::string& program_text,
                   const TrainConfig& config, const std::string& out_dir,
                   const std::function<void(const TrainProgress&)>& report = {});

}  // namespace rv::rl
