#include "evolution/feedback/pair_schedule.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <set>
#include <tuple>

namespace rv::evo {

namespace {

using Pair = std::pair<int64_t, int64_t>;  // (low, high)

Pair key(int64_t a, int64_t b) { return {std::min(a, b), std::max(a, b)}; }

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

Assignment read(const Statement& s) {
  return {s.integer(0), static_cast<int>(s.integer(1)), s.integer(2), s.integer(3), s.integer(4),
          s.optional_integer(5)};
}

constexpr const char* kAssignmentColumns = "id, round, evaluator, left_id, right_id, comparison";

// What the schedule knows about a round when it picks a pair.
struct Load {
  std::map<int64_t, int> judged;   // comparisons in this round
  std::map<int64_t, int> busy;     // judged + handed out and unanswered
  std::map<Pair, int> pair_times;  // assignments of the pair in this round, anyone's
  std::set<Pair> seen;             // pairs this evaluator was ever given
};

Load load_of(RunDb& db, const FeedbackRound& round, int64_t evaluator) {
  Load l;
  l.judged = round_comparison_counts(db, round);
  l.busy = l.judged;
  Statement s = db.db().prepare("SELECT left_id, right_id, comparison IS NULL FROM assignments WHERE round = ?");
  s.bind(1, int64_t{round.generation});
  while (s.step()) {
    ++l.pair_times[key(s.integer(0), s.integer(1))];
    if (s.integer(2)) ++l.busy[s.integer(0)], ++l.busy[s.integer(1)];
  }
  Statement e = db.db().prepare("SELECT low_id, high_id FROM assignments WHERE evaluator = ?");
  e.bind(1, evaluator);
  while (e.step()) l.seen.insert({e.integer(0), e.integer(1)});
  return l;
}

std::optional<int64_t> opponent(int64_t a, const std::vector<int64_t>& pool, Load& l) {
  std::optional<int64_t> best;
  std::tuple<int, int, int64_t> best_score;
  for (int64_t b : pool) {
    if (b == a || l.seen.contains(key(a, b))) continue;
    std::tuple<int, int, int64_t> score{l.pair_times[key(a, b)], l.busy[b], b};
    if (!best || score < best_score) best = b, best_score = score;
  }
  return best;
}

std::vector<int64_t> earlier_rated(RunDb& db, int g) {
  std::vector<int64_t> out;
  for (const Individual& i : db.all()) {
    if (i.generation < g && i.status == Status::Rated) out.push_back(i.id);
  }
  return out;
}

Assignment hand_out(RunDb& db, int round, int64_t evaluator, int64_t a, int64_t b) {
  if ((evaluator + a + b) % 2 == 1) std::swap(a, b);  // each side gets the new individual about as often
  Pair k = key(a, b);
  db.db().prepare("INSERT INTO assignments(round, evaluator, left_id, right_id, low_id, high_id, issued_at) "
                  "VALUES(?,?,?,?,?,?,?)")
      .bind_all({int64_t{round}, evaluator, a, b, k.first, k.second, now_seconds()})
      .run();
  return {db.db().last_insert_id(), round, evaluator, a, b, std::nullopt};
}

std::optional<Assignment> unanswered(RunDb& db, int round, int64_t evaluator) {
  Statement s = db.db().prepare(fmt::format(
      "SELECT {} FROM assignments WHERE evaluator = ? AND round = ? AND comparison IS NULL ORDER BY id LIMIT 1",
      kAssignmentColumns));
  s.bind_all({evaluator, int64_t{round}});
  if (!s.step()) return std::nullopt;
  return read(s);
}

}  // namespace

std::map<int64_t, int> round_comparison_counts(RunDb& db, const FeedbackRound& round) {
  std::map<int64_t, int> out;
  for (int64_t id : round.individuals) out[id] = 0;
  Statement s = db.db().prepare("SELECT left_id, right_id FROM comparisons WHERE round = ?");
  s.bind(1, int64_t{round.generation});
  while (s.step()) ++out[s.integer(0)], ++out[s.integer(1)];
  return out;
}

bool round_complete(RunDb& db, const FeedbackRound& round, int min_comparisons) {
  std::map<int64_t, int> counts = round_comparison_counts(db, round);
  return std::all_of(round.individuals.begin(), round.individuals.end(),
                     [&](int64_t id) { return counts[id] >= min_comparisons; });
}

std::optional<Assignment> next_pair(RunDb& db, const Evaluator& evaluator, int min_comparisons) {
  std::optional<Assignment> out;
  db.db().transaction([&] {
    std::optional<FeedbackRound> round = open_feedback_round(db);
    if (!round) return;
    if ((out = unanswered(db, round->generation, evaluator.id))) return;
    Load l = load_of(db, *round, evaluator.id);
    std::vector<int64_t> needing;
    for (int64_t id : round->individuals) {
      if (l.judged[id] < min_comparisons) needing.push_back(id);
    }
    std::stable_sort(needing.begin(), needing.end(), [&](int64_t a, int64_t b) { return l.busy[a] < l.busy[b]; });
    std::vector<int64_t> earlier = earlier_rated(db, round->generation);
    for (int64_t a : needing) {
      bool earlier_first = l.busy[a] % 2 == 1 && !earlier.empty();
      for (const std::vector<int64_t>* pool : {earlier_first ? &earlier : &round->individuals,
                                               earlier_first ? &round->individuals : &earlier}) {
        if (std::optional<int64_t> b = opponent(a, *pool, l)) {
          out = hand_out(db, round->generation, evaluator.id, a, *b);
          return;
        }
      }
    }
  });
  return out;
}

std::optional<Assignment> find_assignment(RunDb& db, int64_t id) {
  Statement s = db.db().prepare(fmt::format("SELECT {} FROM assignments WHERE id = ?", kAssignmentColumns));
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read(s);
}

namespace {

void check_aspects(const std::vector<std::string>& good, const std::vector<std::string>& bad,
                   const std::vector<std::string>& aspects) {
  std::set<std::string> ticked;
  for (const auto* list : {&good, &bad}) {
    for (const std::string& a : *list) {
      if (std::find(aspects.begin(), aspects.end(), a) == aspects.end()) {
        throw JudgingError(400, fmt::format("unknown aspect `{}`", a));
      }
      if (!ticked.insert(a).second) {
        throw JudgingError(400, fmt::format("aspect `{}` ticked twice for one video", a));
      }
    }
  }
}

}  // namespace

SubmitResult record_judgement(RunDb& db, const Evaluator& evaluator, const Judgement& j,
                              const std::vector<std::string>& aspects) {
  if (j.submission.empty() || j.submission.size() > 128) {
    throw JudgingError(400, "`submission` must be a non-empty id of at most 128 characters");
  }
  check_aspects(j.left_satisfactory, j.left_needs_work, aspects);
  check_aspects(j.right_satisfactory, j.right_needs_work, aspects);
  std::string submission = fmt::format("{}:{}", evaluator.id, j.submission);
  SubmitResult result = SubmitResult::Stored;
  db.db().transaction([&] {
    Statement dup = db.db().prepare("SELECT id FROM comparisons WHERE submission = ?");
    dup.bind(1, submission);
    if (dup.step()) {
      result = SubmitResult::Duplicate;
      return;
    }
    std::optional<Assignment> a = find_assignment(db, j.assignment);
    if (!a || a->evaluator != evaluator.id) throw JudgingError(400, fmt::format("no assignment {} for you", j.assignment));
    if (a->comparison) throw JudgingError(409, "this pair was already judged with another form");
    std::optional<FeedbackRound> round = feedback_round(db, a->round);
    if (!round || round->status != "open") throw JudgingError(409, fmt::format("round {} is closed", a->round));
    Comparison c{a->round, a->left, a->right, j.outcome, j.left_satisfactory, j.left_needs_work,
                 j.right_satisfactory, j.right_needs_work, evaluator.name, submission};
    submit_comparison(db, c);
    db.db().prepare("UPDATE assignments SET comparison = (SELECT id FROM comparisons WHERE submission = ?) WHERE id = ?")
        .bind_all({submission, a->id})
        .run();
  });
  return result;
}

}  // namespace rv::evo
