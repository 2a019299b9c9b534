// Fitness from pairwise preferences by Bradley-Terry maximum likelihood, the
// order-independent alternative to Elo (`feedback.rating =
// "bradley-terry"`). Elo replays the comparisons in the order they were
// made, so the same judgements in another order give other ratings, and it
// says nothing about how sure a rating is. Bradley-Terry fits all
// comparisons at once and gives a confidence interval per individual.
//
// The model: P(i preferred to j) = 1 / (1 + exp(-(theta_i - theta_j))); a
// tie counts as half a win for each side. Ratings are reported on Elo's
// scale, rating = 1500 + theta * 400 / ln 10, because Elo's expected score
// is exactly this probability there: a 200-point gap means the same in
// both systems.
//
// When an individual won (or lost) every comparison the likelihood has no
// maximum. `virtual_ties` adds that many ties per individual against a
// fixed 1500 reference (a weak prior, the usual remedy), which also keeps
// an individual nobody compared at 1500 and fixes the scale's origin. With
// virtual_ties = 0 the fit is the plain maximum-likelihood estimate,
// centred on a mean of 1500; it throws std::invalid_argument when that
// estimate does not exist (a disconnected comparison graph, or a perfect
// record).
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "evolution/feedback/match.h"

namespace rv::evo {

struct BtOptions {
  double virtual_ties = 1.0;  // per individual, against a 1500 reference
  double confidence = 0.95;   // of the intervals
  int max_iterations = 200;   // Newton steps
  double tolerance = 1e-10;   // on the largest step in theta
};

struct BtRating {
  double rating = 1500;      // on Elo's scale
  double std_error = 0;      // of the rating, in rating points
  double lower = 1500, upper = 1500;  // the confidence interval
};

// Ratings of every individual in `matches` and in `also` (individuals that
// may have no comparison yet).
std::map<int64_t, BtRating> bradley_terry(const std::vector<Match>& matches, const std::vector<int64_t>& also = {},
                                          const BtOptions& options = {});

// Rating points per unit of theta: 400 / ln 10.
double bt_scale();

}  // namespace rv::evo
