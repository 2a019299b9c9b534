// FeedbackApi's admin requests (feedback_api.h): the round's state with
// both ratings, and closing the round.
#include <fmt/format.h>

#include <set>

#include "evolution/feedback/bradley_terry.h"
#include "evolution/feedback/feedback_api.h"
#include "evolution/feedback/human_feedback.h"
#include "evolution/feedback/pair_schedule.h"

namespace rv::evo {

namespace {

using nlohmann::json;

json rounds_json(RunDb& db) {
  json out = json::array();
  Statement s = db.db().prepare("SELECT generation, status FROM feedback_rounds ORDER BY generation");
  while (s.step()) out.push_back({{"generation", s.integer(0)}, {"status", s.text(1)}});
  return out;
}

json evaluators_json(RunDb& db) {
  json out = json::array();
  Statement s = db.db().prepare(
      "SELECT e.name, e.role, (SELECT COUNT(*) FROM assignments a WHERE a.evaluator = e.id AND a.comparison IS NOT NULL) "
      "FROM evaluators e ORDER BY e.id");
  while (s.step()) out.push_back({{"name", s.text(0)}, {"role", s.text(1)}, {"judged", s.integer(2)}});
  return out;
}

}  // namespace

json FeedbackApi::ratings_json(const std::vector<int64_t>& round_ids) {
  std::vector<Comparison> all = comparisons(db_);
  std::vector<Match> matches;
  for (const Comparison& c : all) matches.push_back({c.left, c.right, c.outcome});
  std::vector<HumanRating> elo = ratings_from_comparisons(db_, round_ids, RatingMethod::Elo);
  std::map<int64_t, BtRating> bt = bradley_terry(matches, round_ids);
  std::set<int64_t> in_round(round_ids.begin(), round_ids.end());
  json out = json::array();
  for (const HumanRating& r : elo) {
    std::optional<Individual> i = db_.find(r.individual);
    const BtRating& b = bt[r.individual];
    out.push_back({{"id", r.individual}, {"generation", i ? i->generation : -1}, {"in_round", in_round.contains(r.individual)},
                   {"comparisons", r.comparisons}, {"elo", r.fitness}, {"bt", b.rating}, {"bt_lower", b.lower},
                   {"bt_upper", b.upper}, {"feedback", r.feedback}});
  }
  return out;
}

ApiReply FeedbackApi::status(const std::string& token) {
  std::lock_guard lock(mutex_);
  if (!who(token, "admin")) return api_error(403, "the admin token is needed");
  std::optional<FeedbackRound> round = open_feedback_round(db_);
  json body{{"run", run_dir_}, {"env", config_.run.task}, {"generation", db_.last_generation()},
            {"rating", rating_name(config_.feedback.rating)}, {"min_comparisons", config_.feedback.comparisons},
            {"rounds", rounds_json(db_)}, {"evaluators", evaluators_json(db_)}, {"comparisons", comparisons(db_).size()}};
  body["open_round"] = nullptr;
  if (round) {
    json awaiting = json::array();
    for (const auto& [id, n] : round_comparison_counts(db_, *round)) {
      if (n < config_.feedback.comparisons) awaiting.push_back(id);
    }
    body["open_round"] = {{"generation", round->generation}, {"individuals", round->individuals},
                          {"awaiting", awaiting},
                          {"complete", round_complete(db_, *round, config_.feedback.comparisons)}};
  }
  body["ratings"] = ratings_json(round ? round->individuals : std::vector<int64_t>{});
  return {200, body};
}

ApiReply FeedbackApi::close_round(const std::string& token) {
  std::lock_guard lock(mutex_);
  if (!who(token, "admin")) return api_error(403, "the admin token is needed");
  std::optional<FeedbackRound> round = open_feedback_round(db_);
  if (!round) return api_error(409, "no feedback round is open");
  close_round_rated(db_, round->generation, config_.feedback.rating);
  return {200, {{"closed", round->generation}, {"ratings", round_ratings(db_, round->generation).size()}}};
}

}  // namespace rv::evo
