// The `evaluations` table of the run database (evaluation.h).
#include <fmt/format.h>

#include <stdexcept>

#include "evolution/store/run_db.h"

namespace rv::evo {

namespace {

constexpr const char* kEvalColumns =
    "id, individual, purpose, replica, seed, status, attempts, failures, dir, handle, fitness, error";

Evaluation read_evaluation(const Statement& s) {
  Evaluation e;
  e.id = s.integer(0);
  e.individual = s.integer(1);
  e.purpose = parse_eval_purpose(s.text(2));
  e.replica = static_cast<int>(s.integer(3));
  e.seed = static_cast<uint64_t>(s.integer(4));
  e.status = parse_eval_status(s.text(5));
  e.attempts = static_cast<int>(s.integer(6));
  e.failures = static_cast<int>(s.integer(7));
  e.dir = s.text(8);
  e.handle = s.text(9);
  e.fitness = s.optional_real(10);
  e.error = s.text(11);
  return e;
}

std::vector<Evaluation> read_all(Statement& s) {
  std::vector<Evaluation> out;
  while (s.step()) out.push_back(read_evaluation(s));
  return out;
}

}  // namespace

const char* eval_purpose_name(EvalPurpose p) { return p == EvalPurpose::Seed ? "seed" : "final"; }

const char* eval_status_name(EvalStatus s) {
  switch (s) {
    case EvalStatus::Pending: return "pending";
    case EvalStatus::Training: return "training";
    case EvalStatus::Trained: return "trained";
    case EvalStatus::Failed: return "failed";
  }
  return "?";
}

EvalPurpose parse_eval_purpose(const std::string& s) {
  for (EvalPurpose p : {EvalPurpose::Seed, EvalPurpose::Final}) {
    if (s == eval_purpose_name(p)) return p;
  }
  throw std::invalid_argument(fmt::format("unknown evaluation purpose `{}` in the run database", s));
}

EvalStatus parse_eval_status(const std::string& s) {
  for (EvalStatus v : {EvalStatus::Pending, EvalStatus::Training, EvalStatus::Trained, EvalStatus::Failed}) {
    if (s == eval_status_name(v)) return v;
  }
  throw std::invalid_argument(fmt::format("unknown evaluation status `{}` in the run database", s));
}

void RunDb::create_evaluations_table() {
  db_.exec(R"sql(
CREATE TABLE evaluations(
  id INTEGER PRIMARY KEY, individual INTEGER NOT NULL REFERENCES individuals(id),
  purpose TEXT NOT NULL, replica INTEGER NOT NULL, seed INTEGER NOT NULL, status TEXT NOT NULL,
  attempts INTEGER NOT NULL, failures INTEGER NOT NULL, dir TEXT NOT NULL, handle TEXT NOT NULL,
  fitness REAL, error TEXT NOT NULL,
  UNIQUE(individual, purpose, replica));
)sql");
}

int64_t RunDb::add_evaluation(const Evaluation& e) {
  auto guard = db_.lock();
  int64_t id = 0;
  db_.transaction([&] {
    db_.prepare("INSERT OR IGNORE INTO evaluations(individual, purpose, replica, seed, status, attempts, failures, "
                "dir, handle, fitness, error) VALUES(?,?,?,?,?,?,?,?,?,NULL,?)")
        .bind_all({e.individual, std::string(eval_purpose_name(e.purpose)), int64_t{e.replica},
                   static_cast<int64_t>(e.seed), std::string(eval_status_name(e.status)), int64_t{e.attempts},
                   int64_t{e.failures}, e.dir, e.handle, e.error})
        .run();
    Statement s = db_.prepare("SELECT id FROM evaluations WHERE individual = ? AND purpose = ? AND replica = ?");
    s.bind_all({e.individual, std::string(eval_purpose_name(e.purpose)), int64_t{e.replica}});
    if (!s.step()) throw DbError("an evaluation row vanished right after it was inserted");
    id = s.integer(0);
  });
  return id;
}

void RunDb::update_evaluation(const Evaluation& e) {
  auto guard = db_.lock();
  db_.prepare("UPDATE evaluations SET status=?, attempts=?, failures=?, dir=?, handle=?, fitness=?, error=? WHERE id=?")
      .bind_all({std::string(eval_status_name(e.status)), int64_t{e.attempts}, int64_t{e.failures}, e.dir, e.handle,
                 e.fitness ? DbValue(*e.fitness) : DbValue(), e.error, e.id})
      .run();
}

std::optional<Evaluation> RunDb::find_evaluation(int64_t id) const {
  auto guard = db_.lock();
  Statement s = db_.prepare(fmt::format("SELECT {} FROM evaluations WHERE id = ?", kEvalColumns));
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_evaluation(s);
}

std::vector<Evaluation> RunDb::evaluations() const {
  auto guard = db_.lock();
  Statement s = db_.prepare(fmt::format("SELECT {} FROM evaluations ORDER BY individual, purpose, replica", kEvalColumns));
  return read_all(s);
}

std::vector<Evaluation> RunDb::evaluations_of(int64_t individual, EvalPurpose purpose) const {
  auto guard = db_.lock();
  Statement s = db_.prepare(fmt::format(
      "SELECT {} FROM evaluations WHERE individual = ? AND purpose = ? ORDER BY replica", kEvalColumns));
  s.bind_all({individual, std::string(eval_purpose_name(purpose))});
  return read_all(s);
}

std::string RunDb::canonical_evaluations() const {
  std::string out;
  for (const Evaluation& e : evaluations()) {
    out += fmt::format("evaluation individual {} {} {} seed {} {} fit {} failures {} error: {}\n", e.individual,
                       eval_purpose_name(e.purpose), e.replica, e.seed, eval_status_name(e.status),
                       e.fitness ? fmt::format("{:.17g}", *e.fitness) : "-", e.failures, e.error);
  }
  return out;
}

}  // namespace rv::evo
