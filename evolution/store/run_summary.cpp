// The run summaries shared by `runs` and `report` (run_summary.h).
#include "evolution/store/run_summary.h"

namespace rv::evo {

bool beats_best(const Individual& candidate, const std::optional<double>& best_fitness) {
  return candidate.status == Status::Rated && candidate.fitness && (!best_fitness || *candidate.fitness > *best_fitness);
}

void CompileRates::add(const Individual& individual) {
  duplicates += individual.duplicates;
  if (!individual.compiled_first_try) return;
  ++proposals;
  first_try += *individual.compiled_first_try;
  after_repair += individual.status != Status::Invalid;
}

CompileRates& CompileRates::operator+=(const CompileRates& other) {
  proposals += other.proposals;
  first_try += other.first_try;
  after_repair += other.after_repair;
  duplicates += other.duplicates;
  return *this;
}

}  // namespace rv::evo
