#include "evolution/feedback/human_feedback.h"

#include <fmt/format.h>

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "evolution/feedback/bradley_terry.h"
#include "evolution/feedback/feedback_text.h"

namespace rv::evo {

namespace {

using nlohmann::json;

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

const char* outcome_name(Outcome o) {
  return o == Outcome::LeftWins ? "left" : o == Outcome::RightWins ? "right" : "tie";
}

Outcome parse_outcome(const std::string& s) {
  if (s == "left") return Outcome::LeftWins;
  if (s == "right") return Outcome::RightWins;
  return Outcome::Tie;
}

json aspects(const std::vector<std::string>& good, const std::vector<std::string>& bad) {
  return {{"satisfactory", good}, {"needs_improvement", bad}};
}

FeedbackRound read_round(const Statement& s) {
  return {static_cast<int>(s.integer(0)), s.text(1),
          json::parse(s.text(2)).get<std::vector<int64_t>>()};
}

}  // namespace

std::optional<FeedbackRound> feedback_round(RunDb& db, int generation) {
  Statement s = db.db().prepare("SELECT generation, status, individuals FROM feedback_rounds WHERE generation = ?");
  s.bind(1, int64_t{generation});
  if (!s.step()) return std::nullopt;
  return read_round(s);
}

std::optional<FeedbackRound> open_feedback_round(RunDb& db) {
  Statement s = db.db().prepare(
      "SELECT generation, status, individuals FROM feedback_rounds WHERE status = 'open' ORDER BY generation LIMIT 1");
  if (!s.step()) return std::nullopt;
  return read_round(s);
}

void open_round(RunDb& db, int generation, const std::vector<int64_t>& individuals) {
  db.db().transaction([&] {
    db.db().prepare("INSERT INTO feedback_rounds(generation, status, individuals, opened_at) VALUES(?, 'open', ?, ?) "
                    "ON CONFLICT(generation) DO NOTHING")
        .bind_all({int64_t{generation}, json(individuals).dump(), now_seconds()})
        .run();
    db.log(generation, 0, "feedback", fmt::format("round {} opened for {} individuals", generation, individuals.size()));
  });
}

bool submit_comparison(RunDb& db, const Comparison& c) {
  if (c.left == c.right) throw std::invalid_argument("a comparison needs two different individuals");
  if (c.submission.empty()) throw std::invalid_argument("a comparison needs a submission token");
  bool inserted = false;
  db.db().transaction([&] {
    auto round = feedback_round(db, c.round);
    if (!round || round->status != "open") {
      throw std::invalid_argument(fmt::format("feedback round {} is not open", c.round));
    }
    for (int64_t id : {c.left, c.right}) {
      if (!db.find(id)) throw std::invalid_argument(fmt::format("no individual {}", id));
    }
    Statement s = db.db().prepare(
        "INSERT INTO comparisons(round, left_id, right_id, outcome, left_aspects, right_aspects, evaluator, "
        "submission, created_at) VALUES(?,?,?,?,?,?,?,?,?) ON CONFLICT(submission) DO NOTHING");
    s.bind_all({int64_t{c.round}, c.left, c.right, std::string(outcome_name(c.outcome)),
                aspects(c.left_satisfactory, c.left_needs_work).dump(),
                aspects(c.right_satisfactory, c.right_needs_work).dump(), c.evaluator, c.submission,
                now_seconds()});
    s.run();
    Statement ch = db.db().prepare("SELECT changes()");
    ch.step();
    inserted = ch.integer(0) > 0;
  });
  return inserted;
}

std::vector<Comparison> comparisons(RunDb& db) {
  Statement s = db.db().prepare(
      "SELECT round, left_id, right_id, outcome, left_aspects, right_aspects, evaluator, submission "
      "FROM comparisons ORDER BY id");
  std::vector<Comparison> out;
  while (s.step()) {
    json l = json::parse(s.text(4)), r = json::parse(s.text(5));
    Comparison c;
    c.round = static_cast<int>(s.integer(0));
    c.left = s.integer(1);
    c.right = s.integer(2);
    c.outcome = parse_outcome(s.text(3));
    c.left_satisfactory = l["satisfactory"].get<std::vector<std::string>>();
    c.left_needs_work = l["needs_improvement"].get<std::vector<std::string>>();
    c.right_satisfactory = r["satisfactory"].get<std::vector<std::string>>();
    c.right_needs_work = r["needs_improvement"].get<std::vector<std::string>>();
    c.evaluator = s.text(6);
    c.submission = s.text(7);
    out.push_back(std::move(c));
  }
  return out;
}

void close_round(RunDb& db, int generation, const std::vector<HumanRating>& ratings) {
  db.db().transaction([&] {
    for (const HumanRating& r : ratings) {
      db.db().prepare("INSERT INTO human_ratings(round, individual, fitness, feedback, comparisons) VALUES(?,?,?,?,?) "
                      "ON CONFLICT(round, individual) DO UPDATE SET fitness = excluded.fitness, "
                      "feedback = excluded.feedback, comparisons = excluded.comparisons")
          .bind_all({int64_t{generation}, r.individual, r.fitness, r.feedback, int64_t{r.comparisons}})
          .run();
    }
    db.db().prepare("UPDATE feedback_rounds SET status = 'closed', closed_at = ? WHERE generation = ?")
        .bind_all({now_seconds(), int64_t{generation}})
        .run();
    db.log(generation, 0, "feedback", fmt::format("round {} closed with {} ratings", generation, ratings.size()));
  });
}

std::vector<HumanRating> round_ratings(RunDb& db, int generation) {
  Statement s = db.db().prepare(
      "SELECT individual, fitness, feedback, comparisons FROM human_ratings WHERE round = ? ORDER BY individual");
  s.bind(1, int64_t{generation});
  std::vector<HumanRating> out;
  while (s.step()) out.push_back({s.integer(0), s.real(1), s.text(2), static_cast<int>(s.integer(3))});
  return out;
}

std::vector<HumanRating> ratings_from_comparisons(RunDb& db, const std::vector<int64_t>& individuals,
                                                  RatingMethod method) {
  std::vector<Match> matches;
  std::map<int64_t, AspectTally> tally;
  for (const Comparison& c : comparisons(db)) {
    matches.push_back({c.left, c.right, c.outcome});
    tally[c.left].add(left_score(c.outcome), c.left_satisfactory, c.left_needs_work);
    tally[c.right].add(1.0 - left_score(c.outcome), c.right_satisfactory, c.right_needs_work);
  }
  std::map<int64_t, double> rating;
  if (method == RatingMethod::Elo) {
    rating = elo_ratings(matches);
  } else {
    for (const auto& [id, r] : bradley_terry(matches, individuals)) rating[id] = r.rating;
  }
  std::set<int64_t> ids(individuals.begin(), individuals.end());
  for (const auto& [id, r] : rating) ids.insert(id);
  std::vector<HumanRating> out;
  for (int64_t id : ids) {
    const AspectTally& t = tally[id];
    out.push_back({id, rating.contains(id) ? rating[id] : 1500.0, human_feedback_text(t), t.judged});
  }
  return out;
}

std::vector<HumanRating> elo_ratings_from_comparisons(RunDb& db, const std::vector<int64_t>& individuals) {
  return ratings_from_comparisons(db, individuals, RatingMethod::Elo);
}

void close_round_rated(RunDb& db, int generation, RatingMethod method) {
  auto round = feedback_round(db, generation);
  if (!round) throw std::invalid_argument(fmt::format("no feedback round {}", generation));
  db.db().transaction([&] { close_round(db, generation, ratings_from_comparisons(db, round->individuals, method)); });
}

void close_round_with_elo(RunDb& db, int generation) { close_round_rated(db, generation, RatingMethod::Elo); }

RatingMethod run_rating_method(RunDb& db) {
  std::string text = db.meta("config");
  if (text.empty()) return RatingMethod::Elo;
  return parse_config(text, "run.db config").feedback.rating;
}

}  // namespace rv::evo
