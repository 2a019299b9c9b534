// How a generation's trained individuals get their fitness and feedback
// (the paper's F: trajectories to a score and a text), one class per
// `feedback.mode`:
//   auto       the environment's fitness function from the training result,
//              with the component statistics as the feedback text (REvolve Auto);
//   simulated  a stand-in judge for headless runs and tests: pairwise
//              preferences drawn from the automatic fitness through a
//              Bradley-Terry model with noise, and aspect checkboxes ticked
//              with the same model, rated with `feedback.rating` (Elo or
//              Bradley-Terry) over all comparisons of the run (the human
//              path exactly, without the person);
//   human      renders the videos, opens a feedback round
//              (human_feedback.h) and waits until the feedback server
//              (feedback_server.h) or `revolvec runs close-round` closes it.
// `rate` is idempotent: called again after a kill, it redoes nothing that
// was recorded and reaches the same ratings.
#pragma once

#include <memory>
#include <string>

#include "evolution/algorithm/sampling.h"
#include "evolution/feedback/match.h"
#include "evolution/run/config.h"
#include "evolution/store/run_db.h"

namespace rv::evo {

class FeedbackProvider {
 public:
  virtual ~FeedbackProvider() = default;
  // Rates generation `g`: sets fitness, feedback and status `rated` on its
  // trained individuals (and may re-rate earlier ones). False when the
  // ratings are not available yet (call again later).
  virtual bool rate(RunDb& db, int g) = 0;
  // What the loop is waiting for, for the live view ("" when nothing).
  virtual std::string waiting_for() const { return ""; }
};

std::unique_ptr<FeedbackProvider> make_feedback(const RunConfig& config, const std::string& run_dir);

// One simulated comparison's outcome: Davidson's extension of
// Bradley-Terry, with strengths exp(f / noise) and tie weight nu,
//   P(a wins) = pi_a / (pi_a + pi_b + nu sqrt(pi_a pi_b)),
//   P(tie)    = nu sqrt(pi_a pi_b) / (the same),
// so equal strengths tie with probability nu / (2 + nu) (0.2 for 0.5).
Outcome simulated_outcome(double fitness_a, double fitness_b, double noise, double tie_weight, Rng& rng);

}  // namespace rv::evo
