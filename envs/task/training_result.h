// The result of one training (DIR/result.json): the contract between
// whatever trains a policy on a reward program and whatever reads the
// outcome. `revolvec train` writes it, so does a user's own trainer of an
// external task (docs/tasks.md, "A task revolvec cannot simulate"), and the
// evolution loop, the feedback page and `runs` read it, all through this
// one struct.
//
// A training counts as done only when the file exists, parses, says
// "status": "ok", names the task, steps and seed it was asked for, carries
// a finite fitness, and every video it lists is a WebM file; anything else
// fails the individual with a message saying exactly what was wrong, so a
// trainer that crashed, hung, wrote garbage or a NaN never enters
// selection.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace rv::envs {

// The format's version, written into every file. A reader takes files
// without one (written before it was versioned) as version 1 and refuses a
// newer version than its own with a message saying to update revolvec.
inline constexpr int kTrainingResultVersion = 1;

struct TrainingResult {
  int version = kTrainingResultVersion;  // of the file's format
  std::string status = "ok";            // "ok", or "failed" with `error`
  std::string error;                    // why the training failed
  std::string task;                     // the task's name ("env" in files before tasks were folders)
  int64_t steps = 0;                    // environment steps trained
  uint64_t seed = 0;                    // the seed it was given
  double fitness = 0;                   // the task's fitness: mean over the evaluation episodes
  std::vector<double> episode_fitness;  // evaluation.fitness, one per episode (optional)
  std::string component_stats;          // JSON text of rv::ComponentStats::to_json ("" when absent)
  std::map<std::string, double> aspects;  // aspect label -> measured score in [0, 1] (optional)
  int64_t nonfinite_replacements = 0;   // non-finite reward values the policy replaced
  double steps_per_second = 0, wall_seconds = 0;
  // Files, relative to DIR as written; absolute once read.
  std::vector<std::string> trajectories;  // eval_<k>.traj, which revolvec renders into videos
  std::vector<std::string> videos;        // ready-made video_<k>.webm, shown as they are
  std::string policy, curve;
  nlohmann::json details = nlohmann::json::object();  // whatever else the writer records
  std::string text;                                    // the file as read
};

// The file's JSON: `details` first, the contract's fields over it.
nlohmann::json to_json(const TrainingResult& r);
// Writes DIR/result.json atomically (a temporary file, then a rename).
void write_training_result(const std::string& dir, const TrainingResult& r);

struct ResultCheck {
  std::optional<TrainingResult> result;
  std::string error;  // why there is no result
};

// Parses a result's text; relative paths are resolved against `dir`. Does
// not check what the training was asked for (see read_training_result).
ResultCheck parse_training_result(const std::string& text, const std::string& dir);

// Reads DIR/result.json and checks it against what the training was asked
// for: `task`, `steps` and `seed` must match, each listed video must exist
// and be a WebM file.
ResultCheck read_training_result(const std::string& dir, const std::string& task, int64_t steps, uint64_t seed);

}  // namespace rv::envs
