// What `revolvec runs` and `revolvec report` both say of a run's
// individuals, decided in one place so the two never disagree: which
// individual is the run's best, and how often the LLM operator's proposals
// checked on the first reply and after repair, what an individual's fitness
// seeds spread over, and what the final re-evaluation found.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "evolution/algorithm/interval.h"
#include "evolution/store/individual.h"
#include "evolution/store/run_db.h"

namespace rv::evo {

// Whether `candidate` is better than the best so far (its fitness, if
// any): only a rated individual with a fitness counts, and the first of
// equals stays best.
bool beats_best(const Individual& candidate, const std::optional<double>& best_fitness);

// The LLM operator's compile rates over the individuals added.
struct CompileRates {
  int proposals = 0;     // individuals an LLM proposed (compiled_first_try is known)
  int first_try = 0;     // ... whose first reply checked
  int after_repair = 0;  // ... that checked in the end (not invalid)
  int duplicates = 0;    // proposals rejected as duplicates, over every individual

  void add(const Individual& individual);
  CompileRates& operator+=(const CompileRates& other);
};

// The fitness of each of an individual's training seeds: its own training's
// first, then its trained seed rows (training.seeds_per_individual); empty
// when its own training has no result.
std::vector<double> seed_fitness(const RunDb& db, const Individual& individual);

// One individual of the final re-evaluation (run.final_top_k): its in-run
// fitness beside its mean over fresh seeds.
struct FinalScore {
  int64_t individual = 0;
  std::optional<double> in_run;      // what selection used (the rating in human and simulated modes)
  std::optional<double> in_run_raw;  // the task's fitness during the run (mean of its fitness seeds)
  std::vector<double> values;        // fitness on each fresh seed that trained
  MeanInterval fresh;                // their mean with a 90% bootstrap interval
  int planned = 0, failed = 0;       // fresh-seed trainings asked for; of those, failed
};

struct FinalEvaluation {
  std::vector<FinalScore> scores;  // best re-evaluated mean first
  bool complete = false;           // every planned training has ended
  int64_t best = 0;                // the individual with the best re-evaluated mean (0: none trained)
};

// The final re-evaluation as the run database holds it; nullopt when the
// run has none (not reached yet, or run.final_top_k = 0).
std::optional<FinalEvaluation> final_evaluation(const RunDb& db);
// The run's best: by the final re-evaluation once it is complete, else
// the in-run best (beats_best over every individual).
std::optional<Individual> in_run_best(const RunDb& db);
std::optional<Individual> run_best(const RunDb& db);

// Its JSON, as `runs show --json` and the report carry it.
nlohmann::json to_json(const FinalEvaluation& f);

}  // namespace rv::evo
