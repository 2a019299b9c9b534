#include "support.h"

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>

#include "evolution/execute/executor.h"
#include "evolution/feedback/feedback_provider.h"
#include "evolution/operators/make_operator.h"
#include "evolution/run/run_dir.h"
#include "evolution/store/run_db.h"

namespace rv::evo::test {

namespace fs = std::filesystem;

const char* revolvec_binary() { return REVOLVEC_BINARY; }
const char* fake_trainer_binary() { return FAKE_TRAINER; }

namespace {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

CommandOutput run_command(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
  std::string line = "env";
  for (const std::string& e : env) line += " " + shell_quote(e);
  for (const std::string& a : argv) line += " " + shell_quote(a);
  line += " 2>&1";
  CommandOutput out;
  FILE* p = popen(line.c_str(), "r");
  if (!p) return out;
  char buffer[4096];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, p)) > 0;) out.output.append(buffer, n);
  int status = pclose(p);
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return out;
}

std::string temp_dir(const std::string& name) {
  fs::path p = fs::path(TEST_TMP_DIR) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::vector<std::string> fake_trainer_command() {
  return {FAKE_TRAINER, "{program}", "--task", "{task}", "--steps", "{steps}", "--seed", "{seed}", "--out", "{out}",
          "{warm_start}"};
}

RunConfig fake_run_config(const std::string& env, int generations, int individuals) {
  RunConfig c;
  c.run.task = env;
  c.run.seed = 7;
  c.run.generations = generations;
  c.run.individuals = individuals;
  c.run.islands = 3;
  c.run.island_capacity = 4;
  c.run.migration_interval = 1;
  c.training.command = fake_trainer_command();
  c.training.steps = 1000;
  c.training.slots = 2;
  c.training.timeout_seconds = 30;
  c.run.final_top_k = 0;  // the re-evaluation's own tests (seeds_test.cpp, kill_test.cpp) turn it on
  c.feedback.poll_seconds = 0.05;
  return c;
}

LlmSection fake_llm(const std::string& url) {
  LlmSection l;
  l.base_url = url;
  l.model = "fake";
  l.api_key_env = "";
  l.timeout_seconds = 5;
  l.retries = 3;
  l.backoff_seconds = 0.01;
  l.backoff_max_seconds = 0.05;
  return l;
}

RunConfig fake_llm_run_config(const std::string& url, const std::string& env, int generations, int individuals) {
  RunConfig c = fake_run_config(env, generations, individuals);
  c.op = OperatorKind::Llm;
  c.llm = fake_llm(url);
  return c;
}

LoopEnd evolve(const RunConfig& c, const std::string& dir_path, const std::atomic<bool>* stop) {
  RunDir dir(dir_path);
  fs::create_directories(dir.root());
  dir.lock();
  RunDb db = fs::exists(dir.db_path()) ? RunDb::open(dir.db_path()) : RunDb::create(dir.db_path(), config_to_toml(c));
  auto op = make_operator(c, db);
  auto exec = make_executor(c, dir.root(), REVOLVEC_BINARY);
  auto feedback = make_feedback(c, dir.root());
  LoopHooks hooks{REVOLVEC_BINARY, nullptr, stop};
  EvolutionLoop loop(c, dir, db, *op, *exec, *feedback, hooks);
  return loop.run();
}

std::string dump(const std::string& dir) {
  RunDir d(dir);
  return RunDb::open(d.db_path()).canonical_dump();
}

}  // namespace rv::evo::test
