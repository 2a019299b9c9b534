// The operator a run configuration names: the offline operator, or the LLM
// operator (which needs its API key now, so a missing key fails the start
// of the run rather than its first proposal).
#pragma once

#include <memory>

#include "evolution/operators/operator.h"
#include "evolution/run/config.h"
#include "evolution/store/run_db.h"

namespace rv::evo {

std::unique_ptr<Operator> make_operator(const RunConfig& config, RunDb& db);

}  // namespace rv::evo
