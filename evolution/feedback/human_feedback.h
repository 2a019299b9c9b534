// The human-feedback interface between the evolution loop and the feedback
// server (issue 7), through the run database, so either side can be
// restarted without losing a judgement.
//
// A round per generation:
//   1. The loop, in `human` mode, renders each new individual's evaluation
//      trajectories to videos (individuals/<id>/video_<k>.webm) and calls
//      open_round(g, ids): the round is `open`.
//   2. The server shows pairs (the round's individuals against each other
//      and against earlier generations) and records each judgement with
//      submit_comparison; the submission token makes a resubmitted form
//      count once.
//   3. The server (or `revolvec runs close-round RUN`) closes the round with
//      close_round(g, ratings): one transaction writes a fitness and a
//      feedback text for every individual it rates (earlier generations
//      may be re-rated) and marks the round `closed`.
//      close_round_rated computes the ratings with Elo (or Bradley-Terry)
//      over all of the run's comparisons and the feedback from the ticked
//      aspects (feedback_text.h).
//   4. The loop sees the closed round, copies the ratings into the
//      individuals and goes on with selection.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "evolution/feedback/elo.h"
#include "evolution/run/config.h"
#include "evolution/store/run_db.h"

namespace rv::evo {

struct FeedbackRound {
  int generation = 0;
  std::string status;               // "open" or "closed"
  std::vector<int64_t> individuals; // the generation's trained individuals, to be judged
};

struct Comparison {
  int round = 0;
  int64_t left = 0, right = 0;
  Outcome outcome = Outcome::Tie;
  // Aspect checkboxes (the environment's TaskInfo::aspects) ticked for each side.
  std::vector<std::string> left_satisfactory, left_needs_work;
  std::vector<std::string> right_satisfactory, right_needs_work;
  std::string evaluator;   // who judged (a token's name)
  std::string submission;  // unique per form submission
};

struct HumanRating {
  int64_t individual = 0;
  double fitness = 0;
  std::string feedback;
  int comparisons = 0;
};

std::optional<FeedbackRound> feedback_round(RunDb& db, int generation);
std::optional<FeedbackRound> open_feedback_round(RunDb& db);  // the round being judged, if any
void open_round(RunDb& db, int generation, const std::vector<int64_t>& individuals);

// False when `submission` was recorded before (nothing is written again).
// Throws std::invalid_argument for unknown individuals, a pair of one
// individual with itself or a round that is not open.
bool submit_comparison(RunDb& db, const Comparison& c);
std::vector<Comparison> comparisons(RunDb& db);  // in the order they were made

void close_round(RunDb& db, int generation, const std::vector<HumanRating>& ratings);
std::vector<HumanRating> round_ratings(RunDb& db, int generation);

// Ratings over every comparison of the run (Elo replayed in stored order,
// or Bradley-Terry with one virtual tie per individual); the feedback text
// per individual from the aspects ticked on its side (feedback_text.h).
// Individuals never compared keep 1500.
std::vector<HumanRating> ratings_from_comparisons(RunDb& db, const std::vector<int64_t>& individuals,
                                                  RatingMethod method = RatingMethod::Elo);
std::vector<HumanRating> elo_ratings_from_comparisons(RunDb& db, const std::vector<int64_t>& individuals);
// Closes the round with ratings_from_comparisons of its individuals and of
// everyone compared so far.
void close_round_rated(RunDb& db, int generation, RatingMethod method);
void close_round_with_elo(RunDb& db, int generation);
// The rating method of the run's stored configuration.
RatingMethod run_rating_method(RunDb& db);

}  // namespace rv::evo
