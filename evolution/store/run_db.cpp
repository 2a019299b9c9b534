#include "evolution/store/run_db.h"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace rv::evo {

namespace {

double now_seconds() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

DbValue opt(const std::optional<double>& v) { return v ? DbValue(*v) : DbValue(); }
DbValue opt_bool(const std::optional<bool>& v) {
  return v ? DbValue(int64_t{*v ? 1 : 0}) : DbValue();
}

std::string parents_json(const std::vector<int64_t>& parents) { return nlohmann::json(parents).dump(); }

constexpr const char* kColumns =
    "id, generation, slot, attempt, island, operator, parents, status, program, diagnostics, "
    "operator_note, training_attempts, executor_handle, train_dir, result, raw_fitness, fitness, "
    "feedback, error, selected, llm_calls, llm_tokens, compiled_first_try, repair_rounds, "
    "training_failures, duplicates, llm_cost, warm_from";

Individual read_individual(const Statement& s) {
  Individual i;
  i.id = s.integer(0);
  i.generation = static_cast<int>(s.integer(1));
  i.slot = static_cast<int>(s.integer(2));
  i.attempt = static_cast<int>(s.integer(3));
  i.island = static_cast<int>(s.integer(4));
  i.op = s.text(5);
  i.parents = nlohmann::json::parse(s.text(6)).get<std::vector<int64_t>>();
  i.status = parse_status(s.text(7));
  i.program = s.text(8);
  i.diagnostics = s.text(9);
  i.operator_note = s.text(10);
  i.training_attempts = static_cast<int>(s.integer(11));
  i.executor_handle = s.text(12);
  i.train_dir = s.text(13);
  i.result = s.text(14);
  i.raw_fitness = s.optional_real(15);
  i.fitness = s.optional_real(16);
  i.feedback = s.text(17);
  i.error = s.text(18);
  if (auto v = s.optional_integer(19)) i.selected = *v != 0;
  i.llm_calls = static_cast<int>(s.integer(20));
  i.llm_tokens = s.integer(21);
  if (auto v = s.optional_integer(22)) i.compiled_first_try = *v != 0;
  i.repair_rounds = static_cast<int>(s.integer(23));
  i.training_failures = static_cast<int>(s.integer(24));
  i.duplicates = static_cast<int>(s.integer(25));
  i.llm_cost = s.real(26);
  i.warm_from = nlohmann::json::parse(s.text(27)).get<std::vector<int64_t>>();
  return i;
}

std::vector<DbValue> mutable_values(const Individual& i) {
  return {int64_t{i.island}, i.op, parents_json(i.parents), std::string(status_name(i.status)),
          i.program, i.diagnostics, i.operator_note, int64_t{i.training_attempts},
          i.executor_handle, i.train_dir, i.result, opt(i.raw_fitness), opt(i.fitness),
          i.feedback, i.error, opt_bool(i.selected), int64_t{i.llm_calls}, i.llm_tokens,
          opt_bool(i.compiled_first_try), int64_t{i.repair_rounds}, int64_t{i.training_failures},
          int64_t{i.duplicates}, i.llm_cost, parents_json(i.warm_from)};
}

}  // namespace

const char* status_name(Status s) {
  switch (s) {
    case Status::Proposed: return "proposed";
    case Status::Invalid: return "invalid";
    case Status::Training: return "training";
    case Status::Trained: return "trained";
    case Status::Failed: return "failed";
    case Status::Rated: return "rated";
  }
  return "?";
}

Status parse_status(const std::string& s) {
  for (Status v : {Status::Proposed, Status::Invalid, Status::Training, Status::Trained,
                   Status::Failed, Status::Rated}) {
    if (s == status_name(v)) return v;
  }
  throw std::invalid_argument(fmt::format("unknown individual status `{}` in the run database", s));
}

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::Proposing: return "proposing";
    case Phase::Training: return "training";
    case Phase::Rating: return "rating";
    case Phase::Selecting: return "selecting";
    case Phase::Done: return "done";
  }
  return "?";
}

Phase parse_phase(const std::string& s) {
  for (Phase p : {Phase::Proposing, Phase::Training, Phase::Rating, Phase::Selecting, Phase::Done}) {
    if (s == phase_name(p)) return p;
  }
  throw std::invalid_argument(fmt::format("unknown generation phase `{}` in the run database", s));
}

RunDb RunDb::create(const std::string& path, const std::string& config_toml) {
  if (std::filesystem::exists(path)) {
    throw DbError(fmt::format("the run database {} exists already (resume the run with --resume)", path));
  }
  // Built under another name and renamed, so a kill during creation never
  // leaves a half-made run.db behind.
  std::string tmp = path + ".creating";
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(tmp + suffix);
  {
    RunDb r(Database::open(tmp, true));
    r.db_.transaction([&] {
      r.create_tables();
      r.set_meta("schema_version", std::to_string(kSchemaVersion));
      r.set_meta("config", config_toml);
      r.set_meta("created", fmt::format("{:.3f}", now_seconds()));
    });
    r.db_.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  }
  std::filesystem::rename(tmp, path);
  return open(path);
}

RunDb RunDb::open(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    throw DbError(fmt::format("no run database at {} (a run that was stopped before it was created: start it again)", path));
  }
  RunDb r(Database::open(path, false));
  std::string version = r.meta("schema_version");
  if (version == "1") {
    r.migrate_from_1();
    version = r.meta("schema_version");
  }
  if (version == "2") {
    r.migrate_from_2();
    version = r.meta("schema_version");
  }
  if (version == "3") {
    r.migrate_from_3();
    version = r.meta("schema_version");
  }
  if (version != std::to_string(kSchemaVersion)) {
    throw DbError(fmt::format("{}: run database schema version `{}`, this revolvec reads {}", path,
                              version, kSchemaVersion));
  }
  return r;
}

// Version 2 added what the LLM path records (a call's finish reason, whether
// its tokens are estimated, its cost; an individual's rejected duplicates
// and LLM cost). The columns are added with defaults, so runs made before
// read as if those numbers were zero.
void RunDb::migrate_from_1() {
  db_.transaction([&] {
    db_.exec(R"sql(
ALTER TABLE individuals ADD COLUMN duplicates INTEGER NOT NULL DEFAULT 0;
ALTER TABLE individuals ADD COLUMN llm_cost REAL NOT NULL DEFAULT 0;
ALTER TABLE llm_calls ADD COLUMN finish_reason TEXT NOT NULL DEFAULT '';
ALTER TABLE llm_calls ADD COLUMN estimated INTEGER NOT NULL DEFAULT 0;
ALTER TABLE llm_calls ADD COLUMN cost REAL NOT NULL DEFAULT 0;
)sql");
    set_meta("schema_version", "2");
    log(-1, 0, "migrate", "run database schema 1 -> 2 (LLM finish reasons, token estimates, cost; duplicates)");
  });
}

// Version 3 added the evaluations table: further fitness seeds and the
// final re-evaluation. A run made before has none of either.
void RunDb::migrate_from_2() {
  db_.transaction([&] {
    create_evaluations_table();
    set_meta("schema_version", "3");
    log(-1, 0, "migrate", "run database schema 2 -> 3 (fitness seeds and final re-evaluations)");
  });
}

// Version 4 added the parents an individual's training started from (the
// warm start). A run made before started every training cold.
void RunDb::migrate_from_3() {
  db_.transaction([&] {
    db_.exec("ALTER TABLE individuals ADD COLUMN warm_from TEXT NOT NULL DEFAULT '[]';");
    set_meta("schema_version", "4");
    log(-1, 0, "migrate", "run database schema 3 -> 4 (warm-started trainings)");
  });
}

void RunDb::create_tables() {
  create_evaluations_table();
  db_.exec(R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE individuals(
  id INTEGER PRIMARY KEY, generation INTEGER NOT NULL, slot INTEGER NOT NULL,
  attempt INTEGER NOT NULL, island INTEGER NOT NULL, operator TEXT NOT NULL,
  parents TEXT NOT NULL, status TEXT NOT NULL, program TEXT NOT NULL, diagnostics TEXT NOT NULL,
  operator_note TEXT NOT NULL, training_attempts INTEGER NOT NULL, executor_handle TEXT NOT NULL,
  train_dir TEXT NOT NULL, result TEXT NOT NULL, raw_fitness REAL, fitness REAL,
  feedback TEXT NOT NULL, error TEXT NOT NULL, selected INTEGER, llm_calls INTEGER NOT NULL,
  llm_tokens INTEGER NOT NULL, compiled_first_try INTEGER, repair_rounds INTEGER NOT NULL,
  training_failures INTEGER NOT NULL, created_at REAL NOT NULL, updated_at REAL NOT NULL,
  duplicates INTEGER NOT NULL DEFAULT 0, llm_cost REAL NOT NULL DEFAULT 0,
  warm_from TEXT NOT NULL DEFAULT '[]',
  UNIQUE(generation, slot, attempt));
CREATE TABLE membership(
  island INTEGER NOT NULL, individual INTEGER NOT NULL REFERENCES individuals(id),
  joined INTEGER NOT NULL, left_at INTEGER, reason TEXT NOT NULL,
  PRIMARY KEY(island, individual, joined));
CREATE TABLE generations(
  generation INTEGER PRIMARY KEY, phase TEXT NOT NULL, best REAL, mean REAL,
  trained INTEGER, failed INTEGER, started_at REAL NOT NULL, finished_at REAL);
CREATE TABLE llm_calls(
  id INTEGER PRIMARY KEY, generation INTEGER NOT NULL, slot INTEGER NOT NULL,
  attempt INTEGER NOT NULL, purpose TEXT NOT NULL, request TEXT NOT NULL, response TEXT NOT NULL,
  http_status INTEGER NOT NULL, prompt_tokens INTEGER NOT NULL, completion_tokens INTEGER NOT NULL,
  latency_ms REAL NOT NULL, retry INTEGER NOT NULL, error TEXT NOT NULL, created_at REAL NOT NULL,
  finish_reason TEXT NOT NULL DEFAULT '', estimated INTEGER NOT NULL DEFAULT 0, cost REAL NOT NULL DEFAULT 0);
CREATE TABLE events(
  id INTEGER PRIMARY KEY, time REAL NOT NULL, generation INTEGER, individual INTEGER,
  kind TEXT NOT NULL, message TEXT NOT NULL);
CREATE TABLE feedback_rounds(
  generation INTEGER PRIMARY KEY, status TEXT NOT NULL, individuals TEXT NOT NULL,
  opened_at REAL NOT NULL, closed_at REAL);
CREATE TABLE comparisons(
  id INTEGER PRIMARY KEY, round INTEGER NOT NULL, left_id INTEGER NOT NULL REFERENCES individuals(id),
  right_id INTEGER NOT NULL REFERENCES individuals(id), outcome TEXT NOT NULL,
  left_aspects TEXT NOT NULL, right_aspects TEXT NOT NULL, evaluator TEXT NOT NULL,
  submission TEXT NOT NULL UNIQUE, created_at REAL NOT NULL);
CREATE TABLE human_ratings(
  round INTEGER NOT NULL, individual INTEGER NOT NULL REFERENCES individuals(id),
  fitness REAL NOT NULL, feedback TEXT NOT NULL, comparisons INTEGER NOT NULL,
  PRIMARY KEY(round, individual));
)sql");
}

std::string RunDb::meta(const std::string& key) const {
  auto guard = db_.lock();
  Statement s = db_.prepare("SELECT value FROM meta WHERE key = ?");
  s.bind(1, key);
  return s.step() ? s.text(0) : std::string();
}

void RunDb::set_meta(const std::string& key, const std::string& value) {
  auto guard = db_.lock();
  db_.prepare("INSERT INTO meta(key, value) VALUES(?, ?) ON CONFLICT(key) DO UPDATE SET value = excluded.value")
      .bind_all({key, value})
      .run();
}

int64_t RunDb::insert(const Individual& ind) {
  auto guard = db_.lock();
  std::vector<DbValue> values{int64_t{ind.generation}, int64_t{ind.slot}, int64_t{ind.attempt}};
  for (DbValue& v : mutable_values(ind)) values.push_back(std::move(v));
  double t = now_seconds();
  values.emplace_back(t);
  values.emplace_back(t);
  int64_t id = 0;
  db_.transaction([&] {
    db_.prepare(
           "INSERT INTO individuals(generation, slot, attempt, island, operator, parents, status, "
           "program, diagnostics, operator_note, training_attempts, executor_handle, train_dir, "
           "result, raw_fitness, fitness, feedback, error, selected, llm_calls, llm_tokens, "
           "compiled_first_try, repair_rounds, training_failures, duplicates, llm_cost, warm_from, created_at, updated_at) "
           "VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)")
        .bind_all(values)
        .run();
    id = db_.last_insert_id();
  });
  return id;
}

void RunDb::update(const Individual& ind) {
  auto guard = db_.lock();
  std::vector<DbValue> values = mutable_values(ind);
  values.emplace_back(now_seconds());
  values.emplace_back(ind.id);
  db_.transaction([&] {
    db_.prepare(
           "UPDATE individuals SET island=?, operator=?, parents=?, status=?, program=?, "
           "diagnostics=?, operator_note=?, training_attempts=?, executor_handle=?, train_dir=?, "
           "result=?, raw_fitness=?, fitness=?, feedback=?, error=?, selected=?, llm_calls=?, "
           "llm_tokens=?, compiled_first_try=?, repair_rounds=?, training_failures=?, duplicates=?, llm_cost=?, "
           "warm_from=?, updated_at=? "
           "WHERE id=?")
        .bind_all(values)
        .run();
  });
}

std::optional<Individual> RunDb::find(int64_t id) const {
  auto guard = db_.lock();
  Statement s = db_.prepare(fmt::format("SELECT {} FROM individuals WHERE id = ?", kColumns));
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_individual(s);
}

std::vector<Individual> RunDb::generation(int g) const {
  auto guard = db_.lock();
  Statement s = db_.prepare(fmt::format(
      "SELECT {} FROM individuals WHERE generation = ? ORDER BY slot, attempt", kColumns));
  s.bind(1, int64_t{g});
  std::vector<Individual> out;
  while (s.step()) out.push_back(read_individual(s));
  return out;
}

std::vector<Individual> RunDb::all() const {
  auto guard = db_.lock();
  Statement s = db_.prepare(fmt::format("SELECT {} FROM individuals ORDER BY id", kColumns));
  std::vector<Individual> out;
  while (s.step()) out.push_back(read_individual(s));
  return out;
}

std::optional<Phase> RunDb::phase(int g) const {
  auto guard = db_.lock();
  Statement s = db_.prepare("SELECT phase FROM generations WHERE generation = ?");
  s.bind(1, int64_t{g});
  if (!s.step()) return std::nullopt;
  return parse_phase(s.text(0));
}

void RunDb::set_phase(int g, Phase p) {
  auto guard = db_.lock();
  double t = now_seconds();
  db_.transaction([&] {
    db_.prepare("INSERT INTO generations(generation, phase, started_at) VALUES(?, ?, ?) "
                "ON CONFLICT(generation) DO UPDATE SET phase = excluded.phase")
        .bind_all({int64_t{g}, std::string(phase_name(p)), t})
        .run();
    if (p == Phase::Done) {
      db_.prepare("UPDATE generations SET finished_at = ? WHERE generation = ?")
          .bind_all({t, int64_t{g}})
          .run();
    }
  });
}

void RunDb::set_generation_summary(int g, double best, double mean, int trained, int failed) {
  auto guard = db_.lock();
  db_.prepare("UPDATE generations SET best = ?, mean = ?, trained = ?, failed = ? WHERE generation = ?")
      .bind_all({best, mean, int64_t{trained}, int64_t{failed}, int64_t{g}})
      .run();
}

int RunDb::last_generation() const {
  auto guard = db_.lock();
  Statement s = db_.prepare("SELECT MAX(generation) FROM generations");
  if (!s.step() || s.is_null(0)) return -1;
  return static_cast<int>(s.integer(0));
}

std::vector<Member> RunDb::members_before(int g) const {
  auto guard = db_.lock();
  Statement s = db_.prepare(
      "SELECT island, individual, joined FROM membership WHERE joined < ?1 AND "
      "(left_at IS NULL OR left_at >= ?1) ORDER BY island, joined, individual");
  s.bind(1, int64_t{g});
  std::vector<Member> out;
  while (s.step()) {
    out.push_back({static_cast<int>(s.integer(0)), s.integer(1), static_cast<int>(s.integer(2))});
  }
  return out;
}

std::vector<Member> RunDb::current_members() const {
  auto guard = db_.lock();
  Statement s = db_.prepare(
      "SELECT island, individual, joined FROM membership WHERE left_at IS NULL "
      "ORDER BY island, joined, individual");
  std::vector<Member> out;
  while (s.step()) {
    out.push_back({static_cast<int>(s.integer(0)), s.integer(1), static_cast<int>(s.integer(2))});
  }
  return out;
}

void RunDb::add_member(int island, int64_t individual, int generation, const std::string& reason) {
  auto guard = db_.lock();
  db_.prepare("INSERT INTO membership(island, individual, joined, reason) VALUES(?, ?, ?, ?)")
      .bind_all({int64_t{island}, individual, int64_t{generation}, reason})
      .run();
}

void RunDb::remove_member(int island, int64_t individual, int generation) {
  auto guard = db_.lock();
  db_.prepare("UPDATE membership SET left_at = ? WHERE island = ? AND individual = ? AND left_at IS NULL")
      .bind_all({int64_t{generation}, int64_t{island}, individual})
      .run();
}

void RunDb::add_llm_call(const LlmCallRecord& c) {
  auto guard = db_.lock();
  db_.transaction([&] {
    db_.prepare(
           "INSERT INTO llm_calls(generation, slot, attempt, purpose, request, response, "
           "http_status, prompt_tokens, completion_tokens, latency_ms, retry, error, created_at, finish_reason, "
           "estimated, cost) VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)")
        .bind_all({int64_t{c.generation}, int64_t{c.slot}, int64_t{c.proposal_attempt}, c.purpose,
                   c.request, c.response, int64_t{c.http_status}, c.prompt_tokens,
                   c.completion_tokens, c.latency_ms, int64_t{c.attempt}, c.error, now_seconds(),
                   c.finish_reason, int64_t{c.estimated ? 1 : 0}, c.cost})
        .run();
  });
}

std::vector<LlmCallRecord> RunDb::llm_calls(int generation, int slot, int attempt) const {
  auto guard = db_.lock();
  Statement s = db_.prepare(
      "SELECT purpose, request, response, http_status, prompt_tokens, completion_tokens, "
      "latency_ms, retry, error, finish_reason, estimated, cost FROM llm_calls "
      "WHERE generation = ? AND slot = ? AND attempt = ? "
      "ORDER BY id");
  s.bind_all({int64_t{generation}, int64_t{slot}, int64_t{attempt}});
  std::vector<LlmCallRecord> out;
  while (s.step()) {
    LlmCallRecord c{generation, slot, attempt, s.text(0), s.text(1), s.text(2),
                    static_cast<int>(s.integer(3)), s.integer(4), s.integer(5), s.real(6),
                    static_cast<int>(s.integer(7)), s.text(8), s.text(9), s.integer(10) != 0, s.real(11)};
    out.push_back(std::move(c));
  }
  return out;
}

int64_t RunDb::llm_call_count() const {
  auto guard = db_.lock();
  Statement s = db_.prepare("SELECT COUNT(*) FROM llm_calls");
  s.step();
  return s.integer(0);
}

int64_t RunDb::llm_token_count() const {
  auto guard = db_.lock();
  Statement s = db_.prepare("SELECT COALESCE(SUM(prompt_tokens + completion_tokens), 0) FROM llm_calls");
  s.step();
  return s.integer(0);
}

std::vector<LlmUsage> RunDb::llm_usage() const {
  auto guard = db_.lock();
  Statement s = db_.prepare(
      "SELECT generation, COUNT(*), SUM(error != ''), COALESCE(SUM(prompt_tokens), 0), "
      "COALESCE(SUM(completion_tokens), 0), COALESCE(SUM(CASE WHEN estimated THEN prompt_tokens + completion_tokens "
      "ELSE 0 END), 0), COALESCE(SUM(cost), 0) FROM llm_calls GROUP BY generation ORDER BY generation");
  std::vector<LlmUsage> out;
  while (s.step()) {
    out.push_back({static_cast<int>(s.integer(0)), s.integer(1), s.integer(2), s.integer(3), s.integer(4),
                   s.integer(5), s.real(6)});
  }
  return out;
}

double RunDb::last_llm_call_cost() const {
  auto guard = db_.lock();
  Statement s = db_.prepare("SELECT cost FROM llm_calls ORDER BY id DESC LIMIT 1");
  return s.step() ? s.real(0) : 0.0;
}

LlmUsage total_usage(const std::vector<LlmUsage>& per_generation) {
  LlmUsage t;
  t.generation = -1;
  for (const LlmUsage& u : per_generation) {
    t.calls += u.calls;
    t.failed += u.failed;
    t.prompt_tokens += u.prompt_tokens;
    t.completion_tokens += u.completion_tokens;
    t.estimated_tokens += u.estimated_tokens;
    t.cost += u.cost;
  }
  return t;
}

void RunDb::log(int generation, int64_t individual, const std::string& kind, const std::string& message) {
  auto guard = db_.lock();
  db_.prepare("INSERT INTO events(time, generation, individual, kind, message) VALUES(?, ?, ?, ?, ?)")
      .bind_all({now_seconds(), int64_t{generation}, individual ? DbValue(individual) : DbValue(),
                 kind, message})
      .run();
}

std::string RunDb::canonical_dump() const {
  auto guard = db_.lock();
  std::string out;
  Statement s = db_.prepare(
      "SELECT id, generation, slot, attempt, island, operator, parents, status, program, "
      "diagnostics, operator_note, raw_fitness, fitness, feedback, error, selected, warm_from "
      "FROM individuals ORDER BY id");
  while (s.step()) {
    out += fmt::format("individual {} g{} s{} a{} island {} {} parents {} {} raw {} fit {} sel {} warm {}\n",
                       s.integer(0), s.integer(1), s.integer(2), s.integer(3), s.integer(4),
                       s.text(5), s.text(6), s.text(7),
                       s.is_null(11) ? "-" : fmt::format("{:.17g}", s.real(11)),
                       s.is_null(12) ? "-" : fmt::format("{:.17g}", s.real(12)),
                       s.is_null(15) ? "-" : std::to_string(s.integer(15)), s.text(16));
    out += fmt::format("  note: {}\n  feedback: {}\n  error: {}\n  diagnostics: {}\n{}\n",
                       s.text(10), s.text(13), s.text(14), s.text(9), s.text(8));
  }
  Statement m = db_.prepare(
      "SELECT island, individual, joined, COALESCE(left_at, -1), reason FROM membership "
      "ORDER BY island, individual, joined");
  while (m.step()) {
    out += fmt::format("member island {} individual {} joined {} left {} {}\n", m.integer(0),
                       m.integer(1), m.integer(2), m.integer(3), m.text(4));
  }
  Statement g = db_.prepare("SELECT generation, phase, best, mean, trained, failed FROM generations ORDER BY generation");
  while (g.step()) {
    out += fmt::format("generation {} {} best {:.17g} mean {:.17g} trained {} failed {}\n",
                       g.integer(0), g.text(1), g.real(2), g.real(3), g.integer(4), g.integer(5));
  }
  return out + canonical_evaluations();
}

}  // namespace rv::evo
