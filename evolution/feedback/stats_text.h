// Component statistics as text for the operators and the `auto` feedback:
// per reward output (the total first), the run's step-value min / mean /
// max and the mean episode sum at each checkpoint, flagging components
// whose values hardly move (the paper's hint that training cannot optimise
// a component as written).
#pragma once

#include <string>

namespace rv::evo {

// `stats_json` is ComponentStats::to_json() output ("" gives a note that
// no statistics were recorded). At most `max_checkpoints` checkpoints are
// listed per output (evenly spaced, the last always included).
std::string component_stats_text(const std::string& stats_json, int max_checkpoints = 6);

// The automatic (REvolve Auto) feedback: the fitness in a sentence and the
// statistics above.
std::string auto_feedback_text(double fitness, const std::string& fitness_definition,
                               const std::string& stats_json);

}  // namespace rv::evo
