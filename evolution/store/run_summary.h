// What `revolvec runs` and `revolvec report` both say of a run's
// individuals, decided in one place so the two never disagree: which
// individual is the run's best, and how often the LLM operator's proposals
// checked on the first reply and after repair.
#pragma once

#include <optional>

#include "evolution/store/individual.h"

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

}  // namespace rv::evo
