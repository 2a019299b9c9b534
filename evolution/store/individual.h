// One reward program of a run, as the database stores it: where it came
// from (generation, slot, operator, parents), what happened to it (status,
// training result, fitness, feedback) and where its files are.
//
// Status moves forward only:
//   proposed -> training -> trained -> rated      (selected = 1 or 0 once its generation closes)
//                        \-> failed               (crash, timeout, missing or invalid result)
//   invalid                                       (the operator's program never checked; never trained)
// On resume, `training` goes back to `proposed` and is trained again.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rv::evo {

enum class Status { Proposed, Invalid, Training, Trained, Failed, Rated };

const char* status_name(Status s);
Status parse_status(const std::string& s);  // throws std::invalid_argument

struct Individual {
  int64_t id = 0;
  int generation = 0;
  int slot = 0;                  // position within its generation (0..K-1)
  int attempt = 0;               // operator attempt for that slot
  int island = 0;                // the island it competes for
  std::string op;                // "init:expert", "mutation:perturb-constant", "crossover", "llm:mutation", ...
  std::vector<int64_t> parents;  // ids
  Status status = Status::Proposed;
  std::string program;           // source text (canonical form for offline programs)
  std::string diagnostics;       // JSON diagnostics when invalid (or the operator's error)
  std::string operator_note;     // what the operator did, in a sentence
  int training_attempts = 0;     // trainings started (retries and resumes included)
  int training_failures = 0;     // trainings that ended without a valid result
  std::string executor_handle;   // what the executor needs to find the training again
  std::string train_dir;         // the directory of the current training attempt
  std::string result;            // result.json text of the successful training
  std::optional<double> raw_fitness;  // the environment's fitness function from training
  std::optional<double> fitness;      // what selection uses (auto: raw; human/simulated: rating)
  std::string feedback;          // natural-language feedback shown to the operator
  std::string error;             // why training failed
  std::optional<bool> selected;  // joined its island (decided when its generation closes)
  int llm_calls = 0;
  int64_t llm_tokens = 0;
  std::optional<bool> compiled_first_try;  // LLM: the first reply's program checked
  int repair_rounds = 0;         // LLM: repair requests used
  int duplicates = 0;            // LLM: replies rejected as a copy of a program the run already has
  double llm_cost = 0;           // LLM: what its calls cost (llm.price_per_million_*)
  std::vector<int64_t> warm_from;  // parents whose kept experience its trainings start from (empty: cold)
};

}  // namespace rv::evo
