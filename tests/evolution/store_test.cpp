// The run database: a run made by an older revolvec (schema 1) opens and is
// brought up to date without losing a row, and several threads can record
// LLM calls while another thread's transaction runs.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "evolution/store/run_db.h"
#include "support.h"

using namespace rv::evo;
using namespace rv::evo::test;

namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("run database: a schema 1 run is migrated in place and keeps its rows") {
  std::string dir = temp_dir("store_v1");
  std::string path = dir + "/run.db";
  {
    Database old = Database::open(path, true);
    old.exec(read(std::filesystem::path(REVOLVEC_SOURCE_DIR) / "tests" / "data" / "run_db_v1.sql"));
  }
  RunDb db = RunDb::open(path);
  CHECK(db.meta("schema_version") == std::to_string(RunDb::kSchemaVersion));
  std::optional<Individual> i = db.find(1);
  REQUIRE(i);
  CHECK(i->op == "llm:init");
  CHECK(*i->fitness == 0.5);
  CHECK(i->duplicates == 0);
  CHECK(i->llm_cost == 0);
  CHECK(i->warm_from.empty());  // version 4's column: a cold start
  i->warm_from = {7, 9};
  db.update(*i);
  CHECK(db.find(1)->warm_from == std::vector<int64_t>{7, 9});
  std::vector<LlmCallRecord> calls = db.llm_calls(0, 0, 0);
  REQUIRE(calls.size() == 1);
  CHECK(calls[0].prompt_tokens == 100);
  CHECK(calls[0].finish_reason.empty());
  CHECK(!calls[0].estimated);
  LlmUsage total = total_usage(db.llm_usage());
  CHECK(total.calls == 1);
  CHECK(total.prompt_tokens + total.completion_tokens == 120);
  CHECK(db.evaluations().empty());  // version 3's table, empty for an older run
  Evaluation e;
  e.individual = 1;
  e.replica = 1;
  e.seed = 42;
  int64_t id = db.add_evaluation(e);
  CHECK(db.add_evaluation(e) == id);  // one row per (individual, purpose, replica)
  // A second open finds it current and changes nothing.
  RunDb again = RunDb::open(path);
  CHECK(again.all().size() == 1);
  REQUIRE(again.evaluations().size() == 1);
  CHECK(again.evaluations()[0].seed == 42);
}

TEST_CASE("run database: a newer schema is refused with both versions named") {
  std::string dir = temp_dir("store_newer");
  {
    RunDb db = RunDb::create(dir + "/run.db", "");
    db.set_meta("schema_version", "99");
  }
  CHECK_THROWS_WITH_AS(RunDb::open(dir + "/run.db"), doctest::Contains("schema version `99`, this revolvec reads 4"),
                       DbError);
}

TEST_CASE("run database: threads recording calls never land inside another thread's transaction") {
  std::string dir = temp_dir("store_threads");
  RunDb db = RunDb::create(dir + "/run.db", "");
  std::vector<std::thread> writers;
  for (int t = 0; t < 4; ++t) {
    writers.emplace_back([&db, t] {
      for (int k = 0; k < 25; ++k) {
        LlmCallRecord c;
        c.generation = 0;
        c.slot = t;
        c.purpose = "init";
        c.prompt_tokens = 10;
        c.cost = 0.5;
        db.add_llm_call(c);
      }
    });
  }
  // Meanwhile a transaction that would see the others' rows appear between
  // its own statements if they could interleave.
  db.db().transaction([&] {
    int64_t before = db.llm_call_count();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    CHECK(db.llm_call_count() == before);
  });
  for (std::thread& w : writers) w.join();
  LlmUsage total = total_usage(db.llm_usage());
  CHECK(total.calls == 100);
  CHECK(total.prompt_tokens == 1000);
  CHECK(total.cost == doctest::Approx(50.0));
}
