// A task revolvec cannot simulate: evolution with a trainer that is not
// revolvec (examples/tasks/cart_external/trainer.py, numpy), under the
// external-trainer contract (envs/task/training_result.h, docs/tasks.md),
// and every way a trainer can break that contract failing its individual
// with the reason.
#include <doctest/doctest.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "evolution/feedback/human_feedback.h"
#include "evolution/run/run_dir.h"
#include "evolution/store/run_db.h"
#include "support.h"

namespace rv::evo::test {
namespace {

const std::string kSource = REVOLVEC_SOURCE_DIR;
const std::string kCart = kSource + "/examples/tasks/cart_external";

RunConfig cart_run(std::vector<std::string> command, int generations, int individuals) {
  RunConfig c = fake_run_config(kCart, generations, individuals);
  c.training.command = std::move(command);
  c.training.steps = 1600;  // two iterations of the trainer's random search
  c.training.retries = 0;
  c.training.timeout_seconds = 120;
  return c;
}

std::vector<Individual> all_of(const std::string& dir) { return RunDb::open(RunDir(dir).db_path()).all(); }

TEST_CASE("external task: a Python trainer that is not revolvec evolves two generations") {
  RunConfig c = cart_run({"/usr/bin/python3", "{task}/trainer.py", "--revolvec", "{revolvec}", "--program", "{program}",
                          "--task", "{task}", "--seed", "{seed}", "--steps", "{steps}", "--out", "{out}"},
                         2, 3);
  std::string dir = temp_dir("external_cart");
  REQUIRE(evolve(c, dir) == LoopEnd::Finished);
  std::vector<Individual> all = all_of(dir);
  CHECK(all.size() == 6);
  for (const Individual& i : all) {
    CAPTURE(i.error);
    CHECK(i.status == Status::Rated);
    REQUIRE(i.fitness.has_value());
    CHECK(*i.fitness >= 0.0);
    CHECK(*i.fitness <= 1.0);
    CHECK(i.result.find("\"component_stats\"") != std::string::npos);
    CHECK(i.program.find("for cart(") != std::string::npos);
  }
  CHECK(std::filesystem::exists(RunDir(dir).best_path()));
}

TEST_CASE("external task: a trainer that breaks the contract fails its individual with the reason") {
  struct Case {
    std::string mode, says;
  };
  for (const Case& k : {Case{"no_result", "no result file"}, Case{"malformed", "is not valid JSON"},
                        Case{"no_fitness", "`fitness` must be a finite number"},
                        Case{"wrong_seed", "expected 1600 and"}, Case{"bad_video", "is not a video"},
                        Case{"missing_video", "which does not exist"},
                        Case{"future_version", "format version 2; this revolvec reads version 1 and older"},
                        Case{"bad_version", "`version` must be a positive integer"}}) {
    CAPTURE(k.mode);
    RunConfig c = cart_run({"/usr/bin/python3", kSource + "/tests/evolution/contract_breaker.py", k.mode, "{out}",
                            "{seed}", "{steps}", "cart"},
                           1, 2);
    std::string dir = temp_dir("external_" + k.mode);
    evolve(c, dir);
    std::vector<Individual> all = all_of(dir);
    REQUIRE(all.size() == 2);
    for (const Individual& i : all) {
      CHECK(i.status == Status::Failed);
      CHECK(!i.fitness.has_value());
      CHECK_MESSAGE(i.error.find(k.says) != std::string::npos, i.error);
    }
  }
}

TEST_CASE("external task: a trainer's own WebM videos are what the judging page shows") {
  RunConfig c = cart_run({"/usr/bin/python3", kSource + "/tests/evolution/contract_breaker.py", "video", "{out}",
                          "{seed}", "{steps}", "cart"},
                         1, 2);
  c.feedback.mode = FeedbackMode::Human;
  c.feedback.render_videos = true;
  std::string dir = temp_dir("external_video");
  std::atomic<bool> stop{false};
  std::thread loop([&] { evolve(c, dir, &stop); });
  std::optional<FeedbackRound> round;
  for (int tries = 0; tries < 2400 && !round; ++tries) {  // bounded: two minutes
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!std::filesystem::exists(RunDir(dir).db_path())) continue;
    RunDb db = RunDb::open(RunDir(dir).db_path());
    round = open_feedback_round(db);
  }
  stop = true;
  loop.join();
  REQUIRE(round.has_value());
  REQUIRE(round->individuals.size() == 2);
  for (int64_t id : round->individuals) {
    std::string video = RunDir(dir).individual_dir(id) + "/video_0.webm";
    REQUIRE(std::filesystem::exists(video));
    CHECK(std::filesystem::file_size(video) == 64);  // the trainer's file, copied as it is
  }
}

}  // namespace
}  // namespace rv::evo::test
