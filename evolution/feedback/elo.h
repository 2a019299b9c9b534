// Fitness from pairwise preferences: the Elo rating of the paper (appendix
// B.1: K = 32, every individual starts at 1500, E_A = 1 / (1 + 10^((R_B -
// R_A) / 400)), a tie scores 0.5), replayed over all comparisons of the run
// in the order they were made, so ratings stay comparable across
// generations. The simulated judge and the human-feedback rounds use it;
// bradley_terry.h is the order-independent alternative.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "evolution/feedback/match.h"

namespace rv::evo {

std::map<int64_t, double> elo_ratings(const std::vector<Match>& matches, double k = 32,
                                      double start = 1500);

}  // namespace rv::evo
