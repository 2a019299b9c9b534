// What `revolvec report RUN1 RUN2 ... --compare` shows: several runs side
// by side, grouped into methods (strategy, operator and feedback mode), so
// the runs of the comparison study over seeds become one best-so-far curve
// per method with a band from the lowest to the highest seed (against the
// generation and against cumulative environment steps), and a table of
// every run's final best. Built from each run's report model.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "evolution/report/report_model.h"

namespace rv::evo {

struct ComparedRun {
  std::string run, method, state;
  uint64_t seed = 0;
  std::vector<std::optional<double>> best_so_far;  // per generation
  std::vector<int64_t> cumulative_steps;
  std::optional<double> final_best;
  int64_t environment_steps = 0;
};

// Best so far over a method's runs at each point of an axis: their mean,
// lowest and highest; empty where no run of the method has a value there.
struct SeedBand {
  std::vector<std::optional<double>> mean, low, high;
};

struct MethodBand {
  std::string method;
  std::vector<std::size_t> runs;                 // indices into RunComparison::runs
  std::vector<std::optional<double>> mean, low, high;  // best so far per generation over its runs
  SeedBand by_steps;                             // at each of RunComparison::steps
  std::optional<double> final_mean, final_sd;    // of the runs' final best
};

struct RunComparison {
  std::vector<ComparedRun> runs;
  std::vector<MethodBand> methods;  // in the order they first appear
  // The steps axis shared by every method: each cumulative step count at
  // which some run ended a generation, ascending. A run's best so far at a
  // step count is that of its last generation ended by then, and a run
  // counts only up to the steps it reached.
  std::vector<int64_t> steps;
  std::vector<std::string> gaps;    // e.g. runs of different tasks
};

// "revolve · offline · auto".
std::string method_name(const ReportOverview& o);

RunComparison compare_runs(const std::vector<RunReport>& reports);

nlohmann::json to_json(const RunComparison& c);

}  // namespace rv::evo
