// One pairwise judgement as the rating systems see it: who was on the left,
// who on the right, and which side the judge preferred (or a tie). Elo
// (elo.h) replays matches in order; Bradley-Terry (bradley_terry.h) fits
// them all at once.
#pragma once

#include <cstdint>

namespace rv::evo {

enum class Outcome { LeftWins, RightWins, Tie };

struct Match {
  int64_t left = 0, right = 0;
  Outcome outcome = Outcome::Tie;
};

// The left side's score: 1 for a win, 0 for a loss, 0.5 for a tie.
inline double left_score(Outcome o) {
  return o == Outcome::LeftWins ? 1.0 : o == Outcome::RightWins ? 0.0 : 0.5;
}

}  // namespace rv::evo
