// Component statistics as text for the operators and the `auto` feedback,
// in the form the paper's prompts describe ("we tracked the values of the
// individual components ... after every <episodes> episodes and noted the
// maximum, mean, minimum values"): the mean episode length at each
// checkpoint, then per reward output (the total first) the run's step-value
// min / mean / max and a small table of the step values' min, mean and max
// and the mean episode sum at each checkpoint.
//
// A component "hardly moves" when training does not change it: the spread
// of its checkpoint means (highest minus lowest) is at most `still_threshold`
// of its size (the largest absolute step value of the run); with a single
// checkpoint, the spread of its step values is used instead. Such a
// component is flagged, with the measured share, because the paper's
// mutation prompt reads this as "training cannot optimise it as written".
#pragma once

#include <string>

namespace rv::evo {

struct StatsTextOptions {
  int max_checkpoints = 8;       // checkpoints shown (evenly spaced, the first and last always)
  double still_threshold = 0.05; // "hardly moves" below this share of the component's size
};

// `stats_json` is ComponentStats::to_json() output ("" gives a note that
// no statistics were recorded).
std::string component_stats_text(const std::string& stats_json, const StatsTextOptions& options = {});

// How much a component moves over training, as a share of its size (see
// above); the number the "hardly moves" flag compares with the threshold.
double movement_share(const std::string& stats_json, const std::string& output);

// The automatic (REvolve Auto) feedback: the fitness in a sentence (with
// the fitness function's definition when one is given) and the statistics.
std::string auto_feedback_text(double fitness, const std::string& fitness_definition, const std::string& stats_json,
                               const StatsTextOptions& options = {});

}  // namespace rv::evo
