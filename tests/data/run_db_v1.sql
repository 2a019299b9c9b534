-- A run database as revolvec wrote it at schema version 1 (before the LLM path
-- recorded finish reasons, estimates, cost and duplicates): the tables and a
-- few rows, for the migration test (tests/evolution/run_test.cpp).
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
  latency_ms REAL NOT NULL, retry INTEGER NOT NULL, error TEXT NOT NULL, created_at REAL NOT NULL);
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
INSERT INTO meta VALUES('schema_version', '1');
INSERT INTO meta VALUES('config', '[run]
env = "loop"
[operator]
kind = "llm"
[llm]
model = "gpt-4"
temperature = 1.0
max_tokens = 2048
');
INSERT INTO meta VALUES('created', '1765000000.000');
INSERT INTO individuals VALUES(1, 0, 0, 0, 0, 'llm:init', '[]', 'rated',
  'reward r for loop(speed: float) {
    component fast = speed
}
', '', 'checked on the first reply', 1, '', '/tmp/x/individuals/1/train-1', '{"fitness": 0.5}', 0.5, 0.5,
  'Fitness 0.5', '', 1, 1, 120, 1, 0, 0, 1765000001.0, 1765000002.0);
INSERT INTO llm_calls VALUES(1, 0, 0, 0, 'init', '{"model":"gpt-4"}', '{"choices":[]}', 200, 100, 20, 812.5, 0, '',
  1765000001.0);
INSERT INTO generations VALUES(0, 'done', 0.5, 0.5, 1, 0, 1765000000.5, 1765000003.0);
