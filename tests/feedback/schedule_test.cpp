// The pair schedule, exactly-once judgements, restarts, ratings across
// generations and the feedback text, on run databases made by hand.
#include <doctest/doctest.h>

#include <set>

#include "evolution/feedback/bradley_terry.h"
#include "evolution/feedback/pair_schedule.h"
#include "evolution/run/run_dir.h"
#include "feedback_support.h"

using namespace rv::evo;
using namespace rv::evo::test;

namespace {

RunDb open_db(const std::string& dir) { return RunDb::open(RunDir(dir).db_path()); }

Judgement verdict(const Assignment& a, const std::string& submission, Outcome o = Outcome::LeftWins) {
  Judgement j;
  j.assignment = a.id;
  j.submission = submission;
  j.outcome = o;
  return j;
}

// Every evaluator judges until the schedule has nothing left for anyone.
std::vector<Assignment> judge_round(RunDb& db, const std::vector<Evaluator>& evs, int q) {
  std::vector<Assignment> given;
  for (bool any = true; any;) {
    any = false;
    for (const Evaluator& e : evs) {
      std::optional<Assignment> a = next_pair(db, e, q);
      if (!a) continue;
      any = true;
      given.push_back(*a);
      CHECK(record_judgement(db, e, verdict(*a, "form-" + std::to_string(a->id)), pendulum_aspects()) ==
            SubmitResult::Stored);
    }
  }
  return given;
}

}  // namespace

TEST_CASE("schedule: every individual reaches Q comparisons; an evaluator never sees a pair twice") {
  TestRun run = make_test_run("schedule_q", 4, 3);
  RunDb db = open_db(run.dir);
  std::vector<Evaluator> evs = invite_evaluators(db, 3);
  std::vector<Assignment> given = judge_round(db, evs, 3);
  std::optional<FeedbackRound> round = feedback_round(db, 0);
  CHECK(round_complete(db, *round, 3));
  for (const auto& [id, n] : round_comparison_counts(db, *round)) CHECK(n >= 3);
  std::map<int64_t, std::set<std::pair<int64_t, int64_t>>> seen;
  for (const Assignment& a : given) {
    CHECK(a.left != a.right);
    CHECK(seen[a.evaluator].insert({std::min(a.left, a.right), std::max(a.left, a.right)}).second);
  }
  CHECK(given.size() <= 8);  // 4 individuals x 3 comparisons / 2 per pair = 6, plus spread over evaluators
  CHECK(!next_pair(db, evs[0], 3));
}

TEST_CASE("schedule: an unanswered pair is shown again, also after a restart; judged pairs survive it") {
  TestRun run = make_test_run("schedule_restart", 3, 2);
  Evaluator e;
  int64_t first = 0;
  {
    RunDb db = open_db(run.dir);
    e = invite_evaluators(db, 1)[0];
    first = next_pair(db, e, 2)->id;
    CHECK(next_pair(db, e, 2)->id == first);
  }
  {
    RunDb db = open_db(run.dir);  // the server restarted
    REQUIRE(evaluator_by_token(db, e.token));
    std::optional<Assignment> a = next_pair(db, e, 2);
    CHECK(a->id == first);
    record_judgement(db, e, verdict(*a, "f1"), pendulum_aspects());
  }
  RunDb db = open_db(run.dir);
  CHECK(comparisons(db).size() == 1);
  CHECK(find_assignment(db, first)->comparison.has_value());
  CHECK(next_pair(db, e, 2)->id != first);
}

TEST_CASE("schedule: a new generation meets its own and earlier generations") {
  TestRun run = make_test_run("schedule_generations", 3, 2);
  RunDb db = open_db(run.dir);
  std::vector<Evaluator> evs = invite_evaluators(db, 4);
  judge_round(db, evs, 2);
  close_round_rated(db, 0, RatingMethod::Elo);
  std::vector<int64_t> g1 = next_test_generation(db, run.dir, 1, 3);
  std::set<int64_t> new_ids(g1.begin(), g1.end());
  int within = 0, across = 0;
  for (const Assignment& a : judge_round(db, evs, 4)) {
    CHECK(a.round == 1);
    int fresh = new_ids.contains(a.left) + new_ids.contains(a.right);
    CHECK(fresh >= 1);
    (fresh == 2 ? within : across) += 1;
  }
  CHECK(within > 0);
  CHECK(across > 0);
}

TEST_CASE("judgement: stored exactly once; wrong pairs, aspects and closed rounds are refused") {
  TestRun run = make_test_run("judgement_once", 3, 2);
  RunDb db = open_db(run.dir);
  std::vector<Evaluator> evs = invite_evaluators(db, 2);
  std::vector<std::string> aspects = pendulum_aspects();
  Assignment a = *next_pair(db, evs[0], 2);
  Judgement j = verdict(a, "abc", Outcome::Tie);
  j.left_satisfactory = {aspects[0]};
  j.right_needs_work = {aspects[1], aspects[2]};
  CHECK(record_judgement(db, evs[0], j, aspects) == SubmitResult::Stored);
  CHECK(record_judgement(db, evs[0], j, aspects) == SubmitResult::Duplicate);
  CHECK(comparisons(db).size() == 1);
  CHECK(comparisons(db)[0].right_needs_work == std::vector<std::string>{aspects[1], aspects[2]});
  auto status_of = [&](const Evaluator& e, const Judgement& x) {
    try {
      record_judgement(db, e, x, aspects);
    } catch (const JudgingError& err) {
      return err.status();
    }
    return 200;
  };
  CHECK(status_of(evs[0], verdict(a, "another form")) == 409);
  Judgement other = verdict(*next_pair(db, evs[1], 2), "x");
  CHECK(status_of(evs[0], other) == 400);  // someone else's pair
  CHECK(status_of(evs[1], verdict(Assignment{999, 0, 0, 0, 0, std::nullopt}, "y")) == 400);
  other.left_satisfactory = {"flies"};
  CHECK(status_of(evs[1], other) == 400);
  other.left_satisfactory = other.left_needs_work = {aspects[0]};
  CHECK(status_of(evs[1], other) == 400);
  close_round_rated(db, 0, RatingMethod::Elo);
  CHECK(status_of(evs[1], verdict(*find_assignment(db, other.assignment), "z")) == 409);
  CHECK(comparisons(db).size() == 1);
}

TEST_CASE("ratings: Elo over all rounds in stored order, Bradley-Terry as the option, feedback from the aspects") {
  TestRun run = make_test_run("ratings", 2, 1);
  RunDb db = open_db(run.dir);
  auto [a, b] = std::pair{run.ids[0], run.ids[1]};
  std::string keep = pendulum_aspects()[0], gentle = pendulum_aspects()[2];
  submit_comparison(db, {0, a, b, Outcome::LeftWins, {keep}, {}, {}, {keep}, "t", "s1"});
  close_round_rated(db, 0, RatingMethod::Elo);
  int64_t c = next_test_generation(db, run.dir, 1, 1)[0];
  submit_comparison(db, {1, c, a, Outcome::LeftWins, {keep, gentle}, {}, {}, {gentle}, "t", "s2"});
  std::vector<HumanRating> elo = ratings_from_comparisons(db, {c}, RatingMethod::Elo);
  std::map<int64_t, double> expected = elo_ratings({{a, b, Outcome::LeftWins}, {c, a, Outcome::LeftWins}});
  REQUIRE(elo.size() == 3);
  for (const HumanRating& r : elo) CHECK(r.fitness == doctest::Approx(expected[r.individual]));
  std::map<int64_t, BtRating> bt = bradley_terry({{a, b, Outcome::LeftWins}, {c, a, Outcome::LeftWins}});
  for (const HumanRating& r : ratings_from_comparisons(db, {c}, RatingMethod::BradleyTerry)) {
    CHECK(r.fitness == doctest::Approx(bt[r.individual].rating));
  }
  const HumanRating& ra = *std::find_if(elo.begin(), elo.end(), [&](const HumanRating& r) { return r.individual == a; });
  CHECK(ra.comparisons == 2);
  CHECK(ra.feedback.find("2 times: preferred once, tied 0 times, not preferred once") != std::string::npos);
  CHECK(ra.feedback.find("Satisfactory: keeps the pole upright (1 of 2 judgements)") != std::string::npos);
  CHECK(ra.feedback.find("Needs improvement: gentle, smooth pushes (1 of 2 judgements)") != std::string::npos);
  close_round_rated(db, 1, RatingMethod::BradleyTerry);
  CHECK(round_ratings(db, 1).size() == 3);  // earlier generations re-rated
  CHECK(run_rating_method(db) == RatingMethod::Elo);
}
