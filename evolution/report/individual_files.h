// What an individual's folder in the run directory holds beyond the
// database row: its training's component statistics and curve, and its
// evaluation videos. Kept apart from report_model.cpp because this is the
// part that meets half-written, deleted or foreign files; each problem
// becomes a gap sentence on the individual instead of an exception.
#pragma once

#include <string>

#include "evolution/report/report_model.h"

namespace rv::evo {

// Fills steps, aspects, stat_*, curve*, videos and gaps of `out` from
// out.ind (its result text and train_dir) and the individual's folder
// under `run_dir`.
void read_individual_files(const std::string& run_dir, ReportIndividual& out);

}  // namespace rv::evo
