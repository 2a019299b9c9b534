// Which pair an evaluator judges next, and recording the judgement.
//
// An open round (human_feedback.h) lists the new generation's individuals.
// Each needs at least Q judged comparisons (`feedback.comparisons`). The
// schedule picks the round individual with the fewest comparisons (judged
// or handed out and not yet answered, so concurrent evaluators spread out)
// among those still under Q, and an opponent for it: alternately from its
// own generation and from the earlier generations' rated individuals (so
// ratings stay comparable across generations), the pair judged least often
// first. An evaluator is never given the same pair twice (UNIQUE in the
// `assignments` table), and keeps the pair it was handed until it answers
// it, so a reload shows the same two videos.
//
// record_judgement stores the answer exactly once: the form's submission
// id is UNIQUE per evaluator, so a resubmitted form returns Duplicate and
// writes nothing; a second, different answer to the same pair is refused.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "evolution/feedback/evaluators.h"
#include "evolution/feedback/human_feedback.h"

namespace rv::evo {

// A request the server refuses; `status` is the HTTP status to answer with.
class JudgingError : public std::runtime_error {
 public:
  JudgingError(int status, const std::string& what) : std::runtime_error(what), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

struct Assignment {
  int64_t id = 0;
  int round = 0;
  int64_t evaluator = 0;
  int64_t left = 0, right = 0;
  std::optional<int64_t> comparison;  // set once answered
};

// The evaluator's unanswered pair, or a new one; nullopt when no round is
// open or nothing is left for this evaluator.
std::optional<Assignment> next_pair(RunDb& db, const Evaluator& evaluator, int min_comparisons);
std::optional<Assignment> find_assignment(RunDb& db, int64_t id);

struct Judgement {
  int64_t assignment = 0;
  std::string submission;  // the form's idempotency key
  Outcome outcome = Outcome::Tie;
  std::vector<std::string> left_satisfactory, left_needs_work;
  std::vector<std::string> right_satisfactory, right_needs_work;
};

enum class SubmitResult { Stored, Duplicate };

// Throws JudgingError: 400 for an unknown assignment (or another
// evaluator's), an aspect the environment does not have or one ticked both
// ways; 409 for a pair answered with another form or a closed round.
SubmitResult record_judgement(RunDb& db, const Evaluator& evaluator, const Judgement& j,
                              const std::vector<std::string>& aspects);

// Judged comparisons per individual in round `g` (every round individual
// present, with 0 when none).
std::map<int64_t, int> round_comparison_counts(RunDb& db, const FeedbackRound& round);
// True when every round individual has at least `min_comparisons`.
bool round_complete(RunDb& db, const FeedbackRound& round, int min_comparisons);

}  // namespace rv::evo
