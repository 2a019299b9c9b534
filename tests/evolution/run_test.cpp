// Whole runs with the fake trainer: determinism for a seed, the strategies,
// training failures of every kind (through LLM replies that tell the fake
// trainer to misbehave), retries, simulated and human feedback.
#include <doctest/doctest.h>

#include <filesystem>
#include <set>
#include <thread>

#include "evolution/feedback/human_feedback.h"
#include "evolution/run/run_dir.h"
#include "evolution/store/run_db.h"
#include "fake_llm_server.h"
#include "support.h"

using namespace rv::evo;
using namespace rv::evo::test;

namespace {

std::vector<Individual> individuals(const std::string& dir) {
  return RunDb::open(RunDir(dir).db_path()).all();
}

// Each name gets its own temperature: programs that differ only in their
// comments and names are the same program to the run (and not trained twice).
std::string program(const std::string& directive, const std::string& name) {
  return "```rv\n# fake-trainer: " + directive + "\nreward " + name +
         " for pendulum(pole_angle: float, cart_position: float) {\n"
         "    let angle_temp = 0." + std::to_string(11 + (name[0] - 'a')) + "\n"
         "    component upright = exp(-abs(pole_angle) / angle_temp)\n"
         "    component centre = -abs(cart_position)\n}\n```\n";
}

}  // namespace

TEST_CASE("run: the offline operator gives the same run for the same seed") {
  RunConfig c = fake_run_config("loop", 3, 4);
  std::string a = temp_dir("determinism_a"), b = temp_dir("determinism_b"), d = temp_dir("determinism_c");
  CHECK(evolve(c, a) == LoopEnd::Finished);
  CHECK(evolve(c, b) == LoopEnd::Finished);
  CHECK(dump(a) == dump(b));
  c.run.seed = 8;
  evolve(c, d);
  CHECK(dump(a) != dump(d));
  std::vector<Individual> all = individuals(a);
  CHECK(all.size() == 12);
  for (const Individual& i : all) {
    CHECK(i.status == Status::Rated);
    CHECK(i.selected.has_value());
    CHECK(std::filesystem::exists(RunDir(a).program_path(i.id)));
  }
  CHECK(std::filesystem::exists(RunDir(a).best_path()));
}

TEST_CASE("run: eureka keeps only the best; the ablations use one operator; budgets are equal") {
  for (Strategy s : {Strategy::Eureka, Strategy::MutationOnly, Strategy::CrossoverOnly}) {
    CAPTURE(strategy_name(s));
    RunConfig c = fake_run_config("pendulum", 3, 4);
    c.run.strategy = s;
    std::string dir = temp_dir(std::string("strategy_") + strategy_name(s));
    CHECK(evolve(c, dir) == LoopEnd::Finished);
    RunDb db = RunDb::open(RunDir(dir).db_path());
    std::vector<Individual> all = db.all();
    CHECK(all.size() == 12);  // N x K trainings whatever the strategy
    for (const Individual& i : all) {
      if (i.generation == 0) continue;
      if (s == Strategy::MutationOnly || s == Strategy::Eureka) CHECK(i.op.rfind("mutation:", 0) == 0);
      if (s == Strategy::CrossoverOnly) CHECK(i.op.find("crossover") == 0);
    }
    if (s == Strategy::Eureka) {
      std::vector<Member> m = db.current_members();
      REQUIRE(m.size() == 1);
      double best = -1;
      for (const Individual& i : all) best = std::max(best, *i.fitness);
      CHECK(*db.find(m[0].individual)->fitness == best);
      for (int g = 1; g < 3; ++g) CHECK(db.members_before(g).size() == 1);
      for (const Individual& i : all) {
        if (i.generation > 0) CHECK(i.parents.size() == 1);
      }
    }
  }
}

TEST_CASE("run: crashes, hangs, garbage, NaN and missing results fail their individual, not the run") {
  FakeLlmServer server({reply(program("none", "a")), reply(program("crash", "b")),
                        reply("no code here"), reply(program("none", "c")),
                        http_error(429), reply(program("garbage", "d")),
                        reply(program("hang", "e")), reply(program("nan", "f")),
                        reply(program("noresult", "g")), reply(program("flaky", "h"))});
  RunConfig c = fake_llm_run_config(server.base_url(), "pendulum", 2, 5);
  c.llm.fail_fast_after = 1000;  // when the script runs out the fake answers 500 to everything: not the point here
  c.training.timeout_seconds = 1.5;
  c.training.retries = 1;
  std::string dir = temp_dir("failures");
  CHECK(evolve(c, dir) == LoopEnd::Finished);
  std::map<std::string, Individual> by_name;
  for (Individual& i : individuals(dir)) {
    if (i.program.empty()) continue;  // the server's script ran out: these proposals failed
    std::size_t at = i.program.find("reward ");
    by_name[i.program.substr(at + 7, 1)] = i;
  }
  REQUIRE(by_name.size() == 8);
  CHECK(by_name["a"].status == Status::Rated);
  CHECK(by_name["b"].status == Status::Failed);
  CHECK(by_name["b"].error.find("killed by signal 6") != std::string::npos);
  CHECK(by_name["b"].training_attempts == 2);  // one retry
  CHECK(by_name["c"].status == Status::Rated);
  CHECK(by_name["c"].repair_rounds == 1);
  CHECK(std::filesystem::exists(RunDir(dir).individual_dir(by_name["c"].id) + "/llm.json"));
  CHECK(by_name["d"].error.find("not valid JSON") != std::string::npos);
  CHECK(by_name["e"].error.find("timeout of 1.5 s") != std::string::npos);
  CHECK(by_name["f"].error.find("fitness") != std::string::npos);
  CHECK(by_name["g"].error.find("no result file") != std::string::npos);
  CHECK(by_name["h"].status == Status::Rated);  // failed once, retried
  CHECK(by_name["h"].training_failures == 1);
  for (const auto& [n, i] : by_name) {
    if (i.status == Status::Failed) CHECK(i.selected == false);
  }
}

TEST_CASE("run: simulated feedback rates with Elo from Bradley-Terry preferences") {
  RunConfig c = fake_run_config("loop", 2, 4);
  c.feedback.mode = FeedbackMode::Simulated;
  std::string dir = temp_dir("simulated");
  CHECK(evolve(c, dir) == LoopEnd::Finished);
  RunDb db = RunDb::open(RunDir(dir).db_path());
  std::vector<Comparison> cmp = comparisons(db);
  CHECK(cmp.size() == 2 * 4 * 4);
  double sum = 0;
  for (const Individual& i : db.all()) {
    REQUIRE(i.fitness);
    sum += *i.fitness;
    CHECK(i.feedback.find("judgements") != std::string::npos);
  }
  CHECK(sum / 8 == doctest::Approx(1500).epsilon(1e-9));  // Elo conserves the mean
  std::string again = temp_dir("simulated_again");
  evolve(c, again);
  CHECK(dump(dir) == dump(again));
}

TEST_CASE("run: human feedback waits for the round to close, then uses the ratings") {
  RunConfig c = fake_run_config("pendulum", 2, 3);
  c.feedback.mode = FeedbackMode::Human;
  c.feedback.render_videos = true;
  std::string dir = temp_dir("human");
  std::atomic<bool> stop{false};
  LoopEnd end = LoopEnd::Stopped;
  std::thread loop([&] { end = evolve(c, dir, &stop); });
  int rounds = 0;
  for (int tries = 0; tries < 6000 && rounds < 2; ++tries) {  // bounded: 5 minutes (rendering under load is slow)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!std::filesystem::exists(RunDir(dir).db_path())) continue;
    RunDb db = RunDb::open(RunDir(dir).db_path());
    std::optional<FeedbackRound> round = open_feedback_round(db);
    if (!round) continue;
    const std::vector<int64_t>& ids = round->individuals;
    REQUIRE(ids.size() == 3);
    Comparison x{round->generation, ids[0], ids[1], Outcome::LeftWins, {"keeps the pole upright"}, {},
                 {}, {"gentle, smooth pushes"}, "tester", "form-" + std::to_string(rounds)};
    CHECK(submit_comparison(db, x));
    CHECK(!submit_comparison(db, x));  // a resubmitted form counts once
    x.submission += "b";
    x.left = ids[2];
    x.outcome = Outcome::Tie;
    CHECK(submit_comparison(db, x));
    close_round_with_elo(db, round->generation);
    ++rounds;
  }
  if (rounds < 2) stop = true;  // gave up: end the loop instead of waiting for it forever
  loop.join();
  CHECK(rounds == 2);
  CHECK(end == LoopEnd::Finished);
  RunDb db = RunDb::open(RunDir(dir).db_path());
  std::vector<Individual> g0 = db.generation(0);
  CHECK(*g0[0].fitness > 1500);
  CHECK(g0[0].feedback.find("Satisfactory: keeps the pole upright") != std::string::npos);
  for (const Individual& i : g0) {
    CHECK(std::filesystem::file_size(RunDir(dir).individual_dir(i.id) + "/video_0.webm") > 1000);
  }
  CHECK_THROWS_WITH(submit_comparison(db, {0, g0[0].id, g0[1].id, Outcome::Tie, {}, {}, {}, {}, "t", "late"}),
                    doctest::Contains("not open"));
}
