// Helpers for the feedback tests: a run database with trained individuals
// and an open round, made directly (no training). Temporary folders and
// whole runs come from tests/evolution/support.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "evolution/run/config.h"
#include "evolution/store/run_db.h"
#include "tests/evolution/support.h"

namespace rv::evo::test {

struct TestRun {
  std::string dir;
  std::vector<int64_t> ids;  // generation 0's individuals
};

// A pendulum run in human mode with `individuals` trained individuals in
// generation 0 (each with a small fake video) and round 0 open.
TestRun make_test_run(const std::string& name, int individuals, int min_comparisons,
                      RatingMethod rating = RatingMethod::Elo);
// Marks the open generation's individuals rated and opens generation `g`
// with `individuals` new trained ones; returns their ids.
std::vector<int64_t> next_test_generation(RunDb& db, const std::string& dir, int g, int individuals);

std::vector<std::string> pendulum_aspects();

}  // namespace rv::evo::test
