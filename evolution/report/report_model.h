// What `revolvec report` shows of a run, gathered in one place: the HTML
// page (report_page.h) only lays out this struct, serialised to JSON, so
// every number of the page can be unit-tested without a browser. It is
// read through the run store (RunDb, RunDir, the human-feedback tables and
// each training's result.json), never from run.db by hand.
//
// Nothing missing stops the report: a training folder that is gone, a
// result that does not parse or a video that is not on disk becomes a gap
// (a sentence in `gaps`), which the page shows where the data would be.
// Only a directory that is not a run, or a database this revolvec cannot
// read, is an error (ReportError).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "evolution/store/individual.h"
#include "evolution/store/run_summary.h"

namespace rv::evo {

struct ReportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One named series over checkpoints (component statistics) or curve rows.
struct Series {
  std::string name;
  std::vector<double> values;
};

struct ParentDiff {
  int64_t parent = 0;
  std::string text;  // as `revolvec diff --run` prints it, without colour
};

struct ReportVideo {
  std::string path;  // relative to the run directory
  bool exists = false;
};

struct Judgement {
  int round = 0;
  int64_t opponent = 0;
  std::string result;  // "won", "lost" or "tie"
  std::string evaluator;
};

struct ReportIndividual {
  Individual ind;
  int64_t steps = 0;                  // environment steps trained (0 without a result)
  std::vector<ParentDiff> diffs;      // one per parent
  std::vector<double> stat_steps;     // component statistics: the checkpoints' step counts
  std::vector<Series> stat_means;     // per component: mean episode sum at each checkpoint
  std::vector<double> curve_steps;    // training curve (curve.csv): the step column
  std::vector<Series> curve;          // its other columns
  std::vector<ReportVideo> videos;
  std::vector<Judgement> judgements;  // human runs
  std::map<std::string, double> aspects;
  std::vector<double> seed_fitness;   // its own training's fitness, then its further seeds' (training.seeds_per_individual)
  double wall_seconds = 0;            // the training's own
  std::vector<std::string> gaps;      // what is missing, in sentences
};

// Best and mean of the individuals that have a fitness, for one generation
// (and island); best_so_far carries the best over earlier generations.
struct FitnessRow {
  int generation = 0;
  std::optional<double> best, mean, best_so_far;
  int64_t cumulative_steps = 0;  // environment steps trained up to and including this generation
};

struct GenerationReport {
  int generation = 0;
  std::string phase;  // "" when not started
  FitnessRow overall;
  std::map<int, FitnessRow> islands;
  int trained = 0, failed = 0, invalid = 0;
  CompileRates rates;  // the LLM operator's, of this generation's individuals
};

// The ratings after each closed feedback round (human or simulated runs).
struct RatingRound {
  int round = 0;
  std::map<int64_t, double> rating;
  std::map<int64_t, std::pair<double, double>> interval;  // Bradley-Terry only
};

struct ReportOverview {
  std::string run, task, strategy, op, feedback, rating;
  int generations = 0, individuals = 0, islands = 0;  // N, K, I as configured
  uint64_t seed = 0;
  int64_t steps_per_training = 0;
  int trainings = 0, trained = 0, failed = 0, invalid = 0;
  int evaluation_trainings = 0;  // of `trainings`: further fitness seeds and the final re-evaluation
  int64_t environment_steps = 0; // every trained training's, those included
  double wall_seconds = 0;     // trainings' own wall times, summed
  std::string state;           // "finished", "running" (the lock's holder is alive) or "stopped"
  std::optional<int64_t> best;  // id
  std::optional<double> best_fitness, best_raw_fitness;
  int64_t llm_calls = 0, llm_failed = 0, llm_tokens = 0;
  double llm_cost = 0;
  CompileRates rates;  // over every generation
};

struct RunReport {
  ReportOverview overview;
  std::vector<GenerationReport> generations;
  std::vector<ReportIndividual> individuals;  // in id order
  std::vector<RatingRound> ratings;
  std::optional<FinalEvaluation> final_evaluation;  // run.final_top_k, once started
  std::vector<std::string> gaps;  // run-wide ones (no ratings in a rated mode, ...)
};

// Reads the run in `run_dir`. Throws ReportError when it is not a run or
// its database cannot be read (a newer schema, a broken file).
RunReport read_report(const std::string& run_dir);

}  // namespace rv::evo
