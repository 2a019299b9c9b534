// A training of an individual beyond its own: a further seed of its fitness
// (training.seeds_per_individual > 1) or a fresh-seed re-evaluation after
// the last generation (run.final_top_k, run.final_evaluation_seeds).
//
// The individual's own training stays in its row (train_dir, result: the
// videos, the component statistics and the feedback come from it); each
// further training is a row of the `evaluations` table with its own seed,
// directory, executor handle, attempts and outcome, so a kill or a failure
// loses or repeats only that one training. A row moves
//   pending -> training -> trained | failed
// and goes back to pending when a resumed loop cannot find its training.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace rv::evo {

enum class EvalPurpose { Seed, Final };  // a fitness seed; a final re-evaluation
enum class EvalStatus { Pending, Training, Trained, Failed };

const char* eval_purpose_name(EvalPurpose p);  // "seed", "final"
const char* eval_status_name(EvalStatus s);
EvalPurpose parse_eval_purpose(const std::string& s);  // throws std::invalid_argument
EvalStatus parse_eval_status(const std::string& s);

struct Evaluation {
  int64_t id = 0;
  int64_t individual = 0;
  EvalPurpose purpose = EvalPurpose::Seed;
  int replica = 0;                // seed: 1..S-1 (0 is the individual's own training); final: 0..E-1
  uint64_t seed = 0;              // the training seed
  EvalStatus status = EvalStatus::Pending;
  int attempts = 0;               // trainings started
  int failures = 0;               // trainings that ended without a valid result
  std::string dir;                // the current attempt's directory
  std::string handle;             // the executor's handle of the current attempt
  std::optional<double> fitness;  // the training's fitness, once trained
  std::string error;              // why the last attempt failed
};

}  // namespace rv::evo
