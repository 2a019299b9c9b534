#include "evolution/feedback/human_feedback.h"

#include <fmt/format.h>

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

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

// "Satisfactory: lane keeping (3 of 4 judgements). Needs improvement: ..."
std::string aspect_feedback(const std::map<std::string, int>& good, const std::map<std::string, int>& bad,
                            int judged) {
  auto list = [&](const std::map<std::string, int>& m) {
    std::vector<std::string> items;
    for (const auto& [aspect, n] : m) items.push_back(fmt::format("{} ({} of {} judgements)", aspect, n, judged));
    return fmt::format("{}", fmt::join(items, ", "));
  };
  if (judged == 0) return "No human judgement yet.";
  std::string text;
  if (!good.empty()) text += "Satisfactory: " + list(good) + ".";
  if (!bad.empty()) text += std::string(text.empty() ? "" : " ") + "Needs improvement: " + list(bad) + ".";
  return text.empty() ? "The judges ticked no aspect." : text;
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

std::vector<HumanRating> elo_ratings_from_comparisons(RunDb& db, const std::vector<int64_t>& individuals) {
  std::vector<Comparison> all = comparisons(db);
  std::vector<Match> matches;
  std::map<int64_t, std::map<std::string, int>> good, bad;
  std::map<int64_t, int> judged;
  for (const Comparison& c : all) {
    matches.push_back({c.left, c.right, c.outcome});
    for (const auto& a : c.left_satisfactory) ++good[c.left][a];
    for (const auto& a : c.left_needs_work) ++bad[c.left][a];
    for (const auto& a : c.right_satisfactory) ++good[c.right][a];
    for (const auto& a : c.right_needs_work) ++bad[c.right][a];
    ++judged[c.left];
    ++judged[c.right];
  }
  std::map<int64_t, double> elo = elo_ratings(matches);
  std::vector<HumanRating> out;
  std::set<int64_t> ids(individuals.begin(), individuals.end());
  for (const auto& [id, rating] : elo) ids.insert(id);
  for (int64_t id : ids) {
    double rating = elo.contains(id) ? elo[id] : 1500.0;
    out.push_back({id, rating, aspect_feedback(good[id], bad[id], judged[id]), judged[id]});
  }
  return out;
}

void close_round_with_elo(RunDb& db, int generation) {
  auto round = feedback_round(db, generation);
  if (!round) throw std::invalid_argument(fmt::format("no feedback round {}", generation));
  close_round(db, generation, elo_ratings_from_comparisons(db, round->individuals));
}

}  // namespace rv::evo
