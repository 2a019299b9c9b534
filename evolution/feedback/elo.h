// Fitness from pairwise preferences: the Elo rating of the paper (appendix
// B.1: K = 32, every individual starts at 1500, E_A = 1 / (1 + 10^((R_B -
// R_A) / 400)), a tie scores 0.5), replayed over all comparisons of the run
// in the order they were made, so ratings stay comparable across
// generations. The simulated judge and the file/DB human-feedback round
// use it; the feedback server (issue 7) may add Bradley-Terry beside it.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

namespace rv::evo {

enum class Outcome { LeftWins, RightWins, Tie };

struct Match {
  int64_t left = 0, right = 0;
  Outcome outcome = Outcome::Tie;
};

std::map<int64_t, double> elo_ratings(const std::vector<Match>& matches, double k = 32,
                                      double start = 1500);

}  // namespace rv::evo
