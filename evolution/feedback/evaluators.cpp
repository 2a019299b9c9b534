#include "evolution/feedback/evaluators.h"

#include <fmt/format.h>

#include <chrono>
#include <random>

namespace rv::evo {

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

Evaluator insert(RunDb& db, const std::string& role) {
  Evaluator e{0, "", role, new_token()};
  db.db().prepare("INSERT INTO evaluators(token, name, role, created_at) VALUES(?, '', ?, ?)")
      .bind_all({e.token, role, now_seconds()})
      .run();
  e.id = db.db().last_insert_id();
  e.name = role == "admin" ? "admin" : fmt::format("evaluator-{}", e.id);
  db.db().prepare("UPDATE evaluators SET name = ? WHERE id = ?").bind_all({e.name, e.id}).run();
  return e;
}

Evaluator read(const Statement& s) { return {s.integer(0), s.text(1), s.text(2), s.text(3)}; }

}  // namespace

void ensure_judging_tables(RunDb& db) {
  db.db().exec(R"sql(
CREATE TABLE IF NOT EXISTS evaluators(
  id INTEGER PRIMARY KEY, token TEXT NOT NULL UNIQUE, name TEXT NOT NULL, role TEXT NOT NULL,
  created_at REAL NOT NULL);
CREATE TABLE IF NOT EXISTS assignments(
  id INTEGER PRIMARY KEY, round INTEGER NOT NULL, evaluator INTEGER NOT NULL REFERENCES evaluators(id),
  left_id INTEGER NOT NULL, right_id INTEGER NOT NULL, low_id INTEGER NOT NULL, high_id INTEGER NOT NULL,
  comparison INTEGER REFERENCES comparisons(id), issued_at REAL NOT NULL,
  UNIQUE(evaluator, low_id, high_id));
)sql");
}

std::string new_token() {
  std::random_device rd;
  std::string out;
  for (int i = 0; i < 4; ++i) out += fmt::format("{:08x}", static_cast<uint32_t>(rd()));
  return out;
}

std::vector<Evaluator> invite_evaluators(RunDb& db, int count) {
  ensure_judging_tables(db);
  std::vector<Evaluator> out;
  db.db().transaction([&] {
    for (int i = 0; i < count; ++i) out.push_back(insert(db, "judge"));
    db.log(-1, 0, "feedback", fmt::format("{} evaluators invited", count));
  });
  return out;
}

Evaluator admin_evaluator(RunDb& db) {
  ensure_judging_tables(db);
  Evaluator e;
  db.db().transaction([&] {
    Statement s = db.db().prepare("SELECT id, name, role, token FROM evaluators WHERE role = 'admin' LIMIT 1");
    e = s.step() ? read(s) : insert(db, "admin");
  });
  return e;
}

std::optional<Evaluator> evaluator_by_token(RunDb& db, const std::string& token) {
  if (token.empty()) return std::nullopt;
  Statement s = db.db().prepare("SELECT id, name, role, token FROM evaluators WHERE token = ?");
  s.bind(1, token);
  if (!s.step()) return std::nullopt;
  return read(s);
}

std::vector<Evaluator> evaluators(RunDb& db) {
  Statement s = db.db().prepare("SELECT id, name, role, token FROM evaluators ORDER BY id");
  std::vector<Evaluator> out;
  while (s.step()) out.push_back(read(s));
  return out;
}

}  // namespace rv::evo
