// Multi-seed fitness (training.seeds_per_individual) and the final
// re-evaluation on fresh seeds (run.final_top_k, run.final_evaluation_seeds),
// with the fake trainer's --seed-noise giving each seed its own luck.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "envs/task/training_result.h"
#include "evolution/run/run_dir.h"
#include "evolution/store/run_db.h"
#include "evolution/store/run_summary.h"
#include "fake_llm_server.h"
#include "support.h"

using namespace rv::evo;
using namespace rv::evo::test;

namespace {

RunConfig noisy_config(int generations, int individuals, double noise) {
  RunConfig c = fake_run_config("loop", generations, individuals);
  c.training.command.push_back("--seed-noise");
  c.training.command.push_back(std::to_string(noise));
  return c;
}

double file_fitness(const std::string& dir) {
  return nlohmann::json::parse(read_file(dir + "/result.json"))["fitness"].get<double>();
}

// Every training seed the run used: the individuals' own and their seed rows.
std::set<uint64_t> training_seeds(const RunDb& db, uint64_t run_seed) {
  std::set<uint64_t> out;
  for (const Individual& i : db.all()) out.insert(training_seed(run_seed, i.generation, i.slot));
  for (const Evaluation& e : db.evaluations()) {
    if (e.purpose == EvalPurpose::Seed) out.insert(e.seed);
  }
  return out;
}

}  // namespace

TEST_CASE("seeds: an individual's fitness is the mean over its derived seeds, each kept") {
  RunConfig c = noisy_config(2, 3, 0.05);
  c.training.seeds_per_individual = 3;
  c.run.final_top_k = 0;
  std::string dir = temp_dir("seeds_mean");
  REQUIRE(evolve(c, dir) == LoopEnd::Finished);
  RunDb db = RunDb::open(RunDir(dir).db_path());
  double widest = 0;
  for (const Individual& i : db.all()) {
    REQUIRE(i.status == Status::Rated);
    std::vector<Evaluation> rows = db.evaluations_of(i.id, EvalPurpose::Seed);
    REQUIRE(rows.size() == 2);
    std::set<uint64_t> seeds{training_seed(c.run.seed, i.generation, i.slot)};
    double sum = file_fitness(i.train_dir);
    for (const Evaluation& e : rows) {
      CHECK(e.status == EvalStatus::Trained);
      CHECK(e.seed == replica_seed(c.run.seed, i.generation, i.slot, e.replica));
      CHECK(*e.fitness == file_fitness(e.dir));  // the row holds what its training wrote
      seeds.insert(e.seed);
      sum += *e.fitness;
    }
    CHECK(seeds.size() == 3);  // three different seeds
    CHECK(*i.raw_fitness == doctest::Approx(sum / 3).epsilon(1e-15));
    std::vector<double> values = seed_fitness(db, i);
    REQUIRE(values.size() == 3);
    widest = std::max(widest, *std::max_element(values.begin(), values.end()) -
                                  *std::min_element(values.begin(), values.end()));
  }
  CHECK(widest > 0.01);  // the seeds' luck differs, and the mean is what selection saw
  CommandOutput show = run_command({revolvec_binary(), "runs", "show", dir});
  CHECK(show.exit_code == 0);
  CHECK(show.output.find("seeds: ") != std::string::npos);
  CommandOutput json_show = run_command({revolvec_binary(), "runs", "show", dir, "--json"});
  nlohmann::json j = nlohmann::json::parse(json_show.output);
  CHECK(j["individuals"][0]["seed_fitness"].size() == 3);
}

TEST_CASE("seeds: the final re-evaluation trains the top k on fresh seeds and names the best by its mean") {
  RunConfig c = noisy_config(3, 4, 0.2);
  c.run.final_top_k = 3;
  c.run.final_evaluation_seeds = 4;
  std::string dir = temp_dir("seeds_final");
  REQUIRE(evolve(c, dir) == LoopEnd::Finished);
  RunDb db = RunDb::open(RunDir(dir).db_path());
  std::vector<Individual> rated;
  for (const Individual& i : db.all()) {
    if (i.status == Status::Rated) rated.push_back(i);
  }
  std::stable_sort(rated.begin(), rated.end(), [](const Individual& a, const Individual& b) { return *a.fitness > *b.fitness; });
  std::set<uint64_t> used = training_seeds(db, c.run.seed);
  std::set<int64_t> evaluated;
  for (const Evaluation& e : db.evaluations()) {
    REQUIRE(e.purpose == EvalPurpose::Final);
    CHECK(e.status == EvalStatus::Trained);
    CHECK(!used.contains(e.seed));  // fresh: no training of the run had it
    evaluated.insert(e.individual);
  }
  CHECK(evaluated == std::set<int64_t>{rated[0].id, rated[1].id, rated[2].id});
  std::optional<FinalEvaluation> f = final_evaluation(db);
  REQUIRE(f);
  CHECK(f->complete);
  REQUIRE(f->scores.size() == 3);
  for (const FinalScore& s : f->scores) {
    CHECK(s.values.size() == 4);
    CHECK(s.fresh.lo <= s.fresh.mean);
    CHECK(s.fresh.mean <= s.fresh.hi);
    CHECK(s.fresh.mean <= f->scores.front().fresh.mean);  // the first is the best
  }
  CHECK(f->best == f->scores.front().individual);
  std::string best_rv = read_file(RunDir(dir).best_path());
  CHECK(best_rv.find(fmt::format("individual {} ", f->best)) != std::string::npos);
  CHECK(best_rv.find("re-evaluated fitness") != std::string::npos);
  CommandOutput best = run_command({revolvec_binary(), "runs", "best", dir});
  CHECK(best.exit_code == 0);
  CHECK(best.output.find(fmt::format("best: individual {} ", f->best)) != std::string::npos);
  CHECK(best.output.find("re-evaluated fitness") != std::string::npos);
  CHECK(best.output.find("in-run fitness") != std::string::npos);
  CommandOutput show = run_command({revolvec_binary(), "runs", "show", dir});
  CHECK(show.output.find("final re-evaluation on fresh seeds") != std::string::npos);
  // A finished run resumed trains nothing again and names the same best.
  REQUIRE(evolve(c, dir) == LoopEnd::Finished);
  RunDb again = RunDb::open(RunDir(dir).db_path());
  for (const Evaluation& e : again.evaluations()) CHECK(e.attempts == 1);
  CHECK(final_evaluation(again)->best == f->best);
}

TEST_CASE("seeds: a seed row that fails is retried in a fresh directory, then fails alone") {
  FakeLlmServer server([](const std::string&) {
    return reply("```rv\n# fake-trainer: flaky\nreward f for pendulum(pole_angle: float) {\n"
                 "    component upright = -abs(pole_angle)\n}\n```\n");
  });
  RunConfig c = fake_llm_run_config(server.base_url(), "pendulum", 1, 1);
  c.training.seeds_per_individual = 2;
  c.training.retries = 1;
  c.run.final_top_k = 1;
  c.run.final_evaluation_seeds = 1;
  std::string dir = temp_dir("seeds_retry");
  REQUIRE(evolve(c, dir) == LoopEnd::Finished);
  RunDb db = RunDb::open(RunDir(dir).db_path());
  std::vector<Evaluation> rows = db.evaluations();
  REQUIRE(rows.size() == 2);
  for (const Evaluation& e : rows) {
    CAPTURE(eval_purpose_name(e.purpose));
    CHECK(e.status == EvalStatus::Trained);
    CHECK(e.attempts == 2);
    CHECK(e.failures == 1);
    CHECK(e.dir.ends_with("-2"));
    CHECK(std::filesystem::exists(e.dir.substr(0, e.dir.size() - 1) + "1/train.log"));  // the failed attempt's log stays
  }
  c.training.retries = 0;  // without retries the row fails and the individual keeps its other seeds
  std::string no_retry = temp_dir("seeds_no_retry");
  REQUIRE(evolve(c, no_retry) == LoopEnd::Finished);
  RunDb db2 = RunDb::open(RunDir(no_retry).db_path());
  for (const Evaluation& e : db2.evaluations()) {
    CHECK(e.status == EvalStatus::Failed);
    CHECK(e.error.find("flaky: first attempt fails") != std::string::npos);
  }
  CHECK(db2.all().front().status == Status::Failed);  // its own training is flaky too
  std::optional<FinalEvaluation> f = final_evaluation(db2);
  CHECK(!f);  // nothing rated, nothing re-evaluated
}

TEST_CASE("seeds: a loop stopped during the final re-evaluation resumes it and ends as an uninterrupted run") {
  RunConfig c = noisy_config(2, 3, 0.1);
  c.run.final_top_k = 2;
  c.run.final_evaluation_seeds = 3;
  c.training.slots = 1;
  std::string reference = temp_dir("seeds_stop_reference");
  REQUIRE(evolve(c, reference) == LoopEnd::Finished);
  std::string dir = temp_dir("seeds_stop");
  setenv("REVOLVEC_FAKE_SLEEP_MS", "150", 1);  // each training takes long enough to be caught
  struct Unset {
    ~Unset() { unsetenv("REVOLVEC_FAKE_SLEEP_MS"); }
  } unset;
  std::atomic<bool> stop{false};
  std::thread watcher([&] {  // stops the loop once the re-evaluation has started
    for (int k = 0; k < 3000 && !stop; ++k) {
      for (const auto& d : std::filesystem::recursive_directory_iterator(dir)) {
        if (d.path().filename() == "final-0-1") stop = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  LoopEnd first = evolve(c, dir, &stop);
  stop = true;
  watcher.join();
  REQUIRE(first == LoopEnd::Stopped);
  RunDb db = RunDb::open(RunDir(dir).db_path());
  CHECK(!final_evaluation(db)->complete);
  REQUIRE(evolve(c, dir) == LoopEnd::Finished);
  CHECK(dump(dir) == dump(reference));
  RunDb after = RunDb::open(RunDir(dir).db_path());
  CHECK(final_evaluation(after)->complete);
  CHECK(final_evaluation(after)->best == final_evaluation(RunDb::open(RunDir(reference).db_path()))->best);
}
