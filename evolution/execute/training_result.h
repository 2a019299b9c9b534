// The result file a training writes (DIR/result.json; the contract of
// `revolvec train`, docs/evolution.md), read and validated.
//
// A training counts as done only when this file exists, parses, says
// "status": "ok" and carries a finite fitness; anything else fails the
// individual with a message saying exactly what was wrong, so a trainer
// that crashed, hung, wrote garbage or a NaN never enters selection.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace rv::evo {

struct TrainingResult {
  double fitness = 0;                  // mean of the environment's fitness over evaluation episodes
  std::vector<double> episode_fitness; // evaluation.fitness
  std::string component_stats;         // JSON text (rv::ComponentStats::to_json), "" when absent
  int64_t nonfinite_replacements = 0;
  double steps_per_second = 0, wall_seconds = 0;
  std::vector<std::string> trajectories;  // absolute paths
  std::string policy, curve;              // absolute paths ("" when absent)
  std::string text;                       // the file as read
};

struct ResultCheck {
  std::optional<TrainingResult> result;
  std::string error;  // why there is no result
};

// Reads DIR/result.json. `expected_env`, `expected_steps` and
// `expected_seed` must match what the file says.
ResultCheck read_training_result(const std::string& dir, const std::string& expected_env,
                                 int64_t expected_steps, uint64_t expected_seed);

}  // namespace rv::evo
