// The run database: a SQLite file (run.db, WAL) in the run directory holding
// everything the loop knows, so that a killed process loses nothing that
// finished. Tables:
//   meta          key/value: schema version, the resolved config, created time
//   individuals   one row per program proposed (see individual.h)
//   membership    which individual sits on which island from which
//                 generation on (left: the generation it was pushed out)
//   generations   one row per generation with its phase and summary numbers
//   llm_calls     every request and reply (tokens, latency, HTTP status)
//   events        a log of state changes, for `revolvec runs show`
//   feedback_rounds, comparisons, human_ratings
//                 the human-feedback interface (feedback/human_feedback.h)
//   evaluations   trainings beyond an individual's own: further fitness
//                 seeds and the final re-evaluation (evaluation.h)
//   evaluators, assignments
//                 the feedback server's tokens and pair schedule, created
//                 when first needed (feedback/evaluators.h, pair_schedule.h)
// Every mutating method is one transaction; callers combine several with
// `db().transaction`. Timestamps are kept apart from the data that decides
// the evolution so two runs can be compared with `canonical_dump`.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "evolution/store/evaluation.h"
#include "evolution/store/individual.h"
#include "evolution/store/sqlite.h"

namespace rv::evo {

enum class Phase { Proposing, Training, Rating, Selecting, Done };
const char* phase_name(Phase p);
Phase parse_phase(const std::string& s);

struct Member {
  int island = 0;
  int64_t individual = 0;
  int joined = 0;  // generation
};

// Stored as soon as it happens, keyed by the proposal (generation, slot,
// attempt) it serves, so a call made before a kill is still counted.
struct LlmCallRecord {
  int generation = 0, slot = 0, proposal_attempt = 0;
  std::string purpose;     // "init", "mutation", "crossover", "repair 1", ...
  std::string request, response;  // JSON texts as sent and received ("" when none)
  int http_status = 0;     // 0 for a network error or timeout
  int64_t prompt_tokens = 0, completion_tokens = 0;
  double latency_ms = 0;
  int attempt = 0;         // retry number
  std::string error;       // "" on success
  std::string finish_reason;  // the reply's (stop, length, ...; "" without a reply)
  bool estimated = false;  // the token counts are estimated from the text (the server sent no usage)
  double cost = 0;         // from the token counts and llm.price_per_million_*
};

// LLM use of one generation (or, from total_usage, of the run).
struct LlmUsage {
  int generation = 0;
  int64_t calls = 0, failed = 0;
  int64_t prompt_tokens = 0, completion_tokens = 0;
  int64_t estimated_tokens = 0;  // of those, estimated from the text
  double cost = 0;
};
LlmUsage total_usage(const std::vector<LlmUsage>& per_generation);

class RunDb {
 public:
  static constexpr int kSchemaVersion = 4;

  // Creates the file and its tables (fails if the database exists).
  static RunDb create(const std::string& path, const std::string& config_toml);
  // Opens an existing run; checks the schema version and brings a run made
  // by an older revolvec up to date (additive changes only).
  static RunDb open(const std::string& path);

  Database& db() { return db_; }

  std::string meta(const std::string& key) const;  // "" when absent
  void set_meta(const std::string& key, const std::string& value);

  int64_t insert(const Individual& ind);  // returns the id
  void update(const Individual& ind);     // every mutable field, by id
  std::optional<Individual> find(int64_t id) const;
  std::vector<Individual> generation(int g) const;  // in (slot, attempt) order
  std::vector<Individual> all() const;              // in id order

  std::optional<Phase> phase(int g) const;  // nullopt: not started
  void set_phase(int g, Phase p);
  void set_generation_summary(int g, double best, double mean, int trained, int failed);
  int last_generation() const;  // -1 when none

  // Islands as they stand before generation `g` is selected (members that
  // joined before `g` and have not left).
  std::vector<Member> members_before(int g) const;
  std::vector<Member> current_members() const;
  void add_member(int island, int64_t individual, int generation, const std::string& reason);
  void remove_member(int island, int64_t individual, int generation);

  void add_llm_call(const LlmCallRecord& call);
  std::vector<LlmCallRecord> llm_calls(int generation, int slot, int attempt) const;
  int64_t llm_call_count() const;
  int64_t llm_token_count() const;
  std::vector<LlmUsage> llm_usage() const;  // per generation that made calls
  double last_llm_call_cost() const;        // 0 without calls

  void log(int generation, int64_t individual, const std::string& kind, const std::string& message);

  // Trainings beyond an individual's own (run_db_evaluations.cpp). `add`
  // inserts the row unless (individual, purpose, replica) has one already,
  // and returns the id of the row that is there.
  int64_t add_evaluation(const Evaluation& e);
  void update_evaluation(const Evaluation& e);  // status, attempts, failures, dir, handle, fitness, error
  std::optional<Evaluation> find_evaluation(int64_t id) const;
  std::vector<Evaluation> evaluations() const;  // by individual, purpose, replica
  std::vector<Evaluation> evaluations_of(int64_t individual, EvalPurpose purpose) const;  // by replica

  // Everything that decides the evolution (individuals without times and
  // paths, membership, generations), as text: equal for equal runs.
  std::string canonical_dump() const;

 private:
  explicit RunDb(Database db) : db_(std::move(db)) {}
  void create_tables();
  void migrate_from_1();
  void migrate_from_2();
  void migrate_from_3();
  void create_evaluations_table();
  std::string canonical_evaluations() const;
  Database db_;
};

}  // namespace rv::evo
