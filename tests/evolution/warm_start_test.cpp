// The warm start in the loop (training.warm_start): which children start
// from which parents, for how many steps, what the trainer is told, and that
// what an individual kept is removed once it is on no island.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "evolution/run/run_dir.h"
#include "evolution/store/run_db.h"
#include "support.h"

using namespace rv::evo;
using namespace rv::evo::test;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json result_in(const std::string& dir) { return json::parse(read_file(dir + "/result.json")); }

RunConfig warm_config(const std::string& mode) {
  RunConfig c = fake_run_config("loop", 3, 4);
  c.training.warm_start = mode;
  c.training.warm_start_steps = 300;
  return c;
}

std::set<int64_t> member_ids(const RunDb& db) {
  std::set<int64_t> out;
  for (const Member& m : db.current_members()) out.insert(m.individual);
  return out;
}

}  // namespace

TEST_CASE("warm start: children start from their parents' kept experience, for warm_start_steps") {
  RunConfig c = warm_config("replay+weights");
  c.training.seeds_per_individual = 2;
  c.run.final_top_k = 2;
  c.run.final_evaluation_seeds = 2;
  std::string dir = temp_dir("warm_loop");
  REQUIRE(evolve(c, dir) == LoopEnd::Finished);
  RunDb db = RunDb::open(RunDir(dir).db_path());
  std::set<int64_t> members = member_ids(db);
  int warm = 0, released = 0;
  for (const Individual& ind : db.all()) {
    CAPTURE(ind.id);
    REQUIRE(ind.status == Status::Rated);
    json r = json::parse(ind.result);
    if (ind.generation == 0 || ind.parents.empty()) CHECK(ind.warm_from.empty());
    if (ind.generation > 0 && !ind.parents.empty()) CHECK_FALSE(ind.warm_from.empty());  // every parent was a member
    for (int64_t p : ind.warm_from) CHECK(std::find(ind.parents.begin(), ind.parents.end(), p) != ind.parents.end());
    CHECK(r["steps"] == (ind.warm_from.empty() ? 1000 : 300));
    CHECK(r.contains("warm_start") == !ind.warm_from.empty());
    if (!ind.warm_from.empty()) {
      ++warm;
      CHECK(r["warm_start"]["parents"].size() == ind.warm_from.size());
    }
    for (const Evaluation& e : db.evaluations_of(ind.id, EvalPurpose::Seed)) {  // a further seed trains as its individual
      json s = result_in(e.dir);
      CHECK(s["steps"] == r["steps"]);
      CHECK(s.contains("warm_start") == !ind.warm_from.empty());
      CHECK_FALSE(fs::exists(e.dir + "/transitions.bin"));  // only an individual's own training keeps
    }
    bool kept = fs::exists(ind.train_dir + "/transitions.bin");
    CHECK(kept == members.contains(ind.id));
    CHECK(fs::exists(ind.train_dir + "/weights") == kept);
    released += !kept;
  }
  CHECK(warm > 0);
  CHECK(released > 0);
  std::vector<Evaluation> finals;
  for (const Evaluation& e : db.evaluations()) {
    if (e.purpose == EvalPurpose::Final) finals.push_back(e);
  }
  REQUIRE(finals.size() == 4);
  for (const Evaluation& e : finals) {  // the re-evaluation measures the program: cold, full length
    json s = result_in(e.dir);
    CHECK(s["steps"] == 1000);
    CHECK_FALSE(s.contains("warm_start"));
  }
}

TEST_CASE("warm start: `replay` keeps no networks; `none` keeps nothing") {
  std::string dir = temp_dir("warm_replay_only");
  REQUIRE(evolve(warm_config("replay"), dir) == LoopEnd::Finished);
  RunDb db = RunDb::open(RunDir(dir).db_path());
  int kept = 0;
  for (const Individual& ind : db.all()) {
    kept += fs::exists(ind.train_dir + "/transitions.bin");
    CHECK_FALSE(fs::exists(ind.train_dir + "/weights"));
  }
  CHECK(kept == static_cast<int>(member_ids(db).size()));
  std::string cold = temp_dir("warm_none");
  REQUIRE(evolve(warm_config("none"), cold) == LoopEnd::Finished);
  for (const Individual& ind : RunDb::open(RunDir(cold).db_path()).all()) {
    CHECK(ind.warm_from.empty());
    CHECK_FALSE(fs::exists(ind.train_dir + "/transitions.bin"));
  }
}

TEST_CASE("warm start: a trainer command without {warm_start} is a configuration error") {
  std::string text = "[training]\nwarm_start = \"replay\"\ncommand = [\"trainer\", \"{program}\", \"--out\", \"{out}\"]\n";
  CHECK_THROWS_WITH(parse_config(text, "run.toml"), doctest::Contains("needs \"{warm_start}\" as an argument of training.command"));
  CHECK_NOTHROW(parse_config(text, "run.toml", {"training.warm_start=none"}));
  CHECK(parse_config("", "run.toml").training.command.back() == "{warm_start}");
}
