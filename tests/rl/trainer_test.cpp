// The training loop: result files, determinism, failures with clear errors,
// and resuming a killed run (which must end with the same result as an
// uninterrupted one).
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "compiler/frontend.h"
#include "envs/schemas.h"
#include "rl/train_config.h"
#include "rl/trainer.h"
#include "tests/support/doc_section.h"
#include "tests/rl/rl_test_support.h"

namespace rv::rl {
namespace {

namespace fs = std::filesystem;

TEST_CASE("a short run writes its result, curve, policy and trajectories") {
  test::Program p = test::program_from_file("envs/pendulum/expert.rv");
  TrainConfig c = test::quick_sac(400);
  fs::path out = test::scratch("rl_short");
  TrainOutcome o = train(p.checked(), p.text, c, out.string());
  REQUIRE_MESSAGE(o.ok, o.error);
  nlohmann::json r = test::read_json(out / "result.json");
  CHECK(r["status"] == "ok");
  CHECK(r["algorithm"] == "sac");
  CHECK(r["steps"] == 400);
  CHECK(r["evaluation"]["episodes"] == 2);
  CHECK(r["fitness"].get<double>() >= 0.0);
  CHECK(r["component_stats"]["outputs"].contains("upright"));
  // what simulated judges see of each aspect, measured on the evaluation episodes
  REQUIRE(r["aspects"].size() == 3);
  for (const char* a : {"keeps the pole upright", "keeps the cart near the middle", "gentle, smooth pushes"}) {
    CAPTURE(a);
    REQUIRE(r["aspects"].contains(a));
    CHECK(r["aspects"][a].get<double>() >= 0.0);
    CHECK(r["aspects"][a].get<double>() <= 1.0);
  }
  CHECK(fs::exists(out / "policy.pt"));
  CHECK(fs::exists(out / "eval_0.traj"));
  CHECK_FALSE(fs::exists(out / "checkpoint"));  // removed once the run finished
  std::ifstream curve(out / "curve.csv");
  std::string header;
  std::getline(curve, header);
  CHECK(header.rfind("step,episodes", 0) == 0);
}

TEST_CASE("same seed, same result (apart from timings)") {
  test::Program p = test::program_from_file("envs/loop/expert.rv");
  TrainConfig c = test::quick_dqn(1500);
  fs::path a = test::scratch("rl_det_a"), b = test::scratch("rl_det_b");
  REQUIRE(train(p.checked(), p.text, c, a.string()).ok);
  REQUIRE(train(p.checked(), p.text, c, b.string()).ok);
  CHECK(test::without_timings(test::read_json(a / "result.json")) ==
        test::without_timings(test::read_json(b / "result.json")));
}

TEST_CASE("a reward rejected by the `error` policy stops the run with a clear error") {
  test::Program p = test::program_from_text(
      "reward r for pendulum(pole_angle: float) {\n    component c = 1.0 / (pole_angle - pole_angle)\n}\n");
  TrainConfig c = test::quick_sac(200);
  c.nonfinite.policy = NonFinitePolicy::Error;
  fs::path out = test::scratch("rl_nonfinite");
  TrainOutcome o = train(p.checked(), p.text, c, out.string());
  CHECK_FALSE(o.ok);
  CHECK(o.error == "reward output `total` is inf");  // 1 / 0
  CHECK(test::read_json(out / "result.json")["status"] == "failed");
}

TEST_CASE("a total beyond float range gets the non-finite policy, counted") {
  test::Program p = test::program_from_text(
      "reward r for pendulum(pole_angle: float) {\n    component c = 1e300 * (pole_angle + 2.0)\n}\n");
  TrainConfig c = test::quick_sac(300);
  fs::path out = test::scratch("rl_float_overflow");
  TrainOutcome o = train(p.checked(), p.text, c, out.string());
  REQUIRE_MESSAGE(o.ok, o.error);  // bounded to 1e6: the learner sees large but finite rewards
  nlohmann::json r = test::read_json(out / "result.json");
  CHECK(r["nonfinite"]["float_overflows"].get<uint64_t>() == 300);
  CHECK(r["nonfinite"]["replacements"].get<uint64_t>() >= 300);
  c.nonfinite.policy = NonFinitePolicy::Error;
  o = train(p.checked(), p.text, c, test::scratch("rl_float_overflow_error").string());
  CHECK_FALSE(o.ok);
  CHECK(o.error.find("beyond the range of the learner's floats") != std::string::npos);
}

TEST_CASE("a non-finite loss stops the run and keeps its state") {
  test::Program p = test::program_from_text(
      "reward r for pendulum(pole_angle: float) {\n    let huge = 1e30\n"
      "    component c = huge * (pole_angle + 2.0)\n}\n");  // fits a float; its square does not
  TrainConfig c = test::quick_sac(800);
  c.checkpoint_every = 50;
  c.sac.learning_starts = 300;  // a few checkpoints before the first (diverging) update
  fs::path out = test::scratch("rl_divergence");
  TrainOutcome o = train(p.checked(), p.text, c, out.string());
  CHECK_FALSE(o.ok);
  CHECK(o.error.find("loss is") != std::string::npos);
  CHECK(test::read_json(out / "result.json")["status"] == "failed");
  CHECK(fs::exists(out / "checkpoint" / "trainer.json"));  // the last good state
  CHECK(fs::exists(out / "curve.csv"));
}

TEST_CASE("bad settings and mismatched environments are errors, not crashes") {
  TrainConfig c;
  CHECK_THROWS_WITH(set_config_value(c, "sac.batchsize=3"), doctest::Contains("did you mean `sac.batch_size`"));
  CHECK_THROWS_WITH(set_config_value(c, "steps=many"), doctest::Contains("must be an integer, got a string"));
  CHECK_THROWS_WITH(set_config_value(c, "sac.hidden=[0]"), doctest::Contains("positive"));
  set_config_value(c, "sac.hidden=[32, 16]");
  CHECK(c.sac.hidden == std::vector<int>{32, 16});
  test::Program p = test::program_from_file("envs/pendulum/expert.rv");
  TrainConfig wrong = test::quick_sac(10);
  wrong.env = "loop";
  TrainOutcome o = train(p.checked(), p.text, wrong, test::scratch("rl_wrong_env").string());
  CHECK_FALSE(o.ok);
  CHECK(o.error.find("slots") != std::string::npos);
}

// Runs `revolvec train` as a child, kills it with SIGKILL once it has written
// a checkpoint, reruns it, and compares with an uninterrupted run.
TEST_CASE("docs/training.md lists every setting with its default") {
  rv::test::check_doc_section(std::filesystem::path(REVOLVEC_SOURCE_DIR) / "docs" / "training.md", "train-config-keys",
                              rv::rl::train_config_table().markdown(rv::rl::TrainConfig{}));
}

TEST_CASE("a killed training resumes and ends as if never interrupted") {
  const char* bin = std::getenv("REVOLVEC_BIN");
  REQUIRE_MESSAGE(bin, "set REVOLVEC_BIN to the revolvec binary");
  fs::path killed = test::scratch("rl_killed"), whole = test::scratch("rl_whole");
  std::vector<std::string> args{bin, "train", (test::source_dir() / "envs/loop/expert.rv").string(),
                                "--steps", "6000", "--seed", "4", "--set", "checkpoint_every=1000",
                                "--set", "log_every=500", "--set", "dqn.learning_starts=500",
                                "--set", "eval_episodes=2"};
  auto with_out = [&](const fs::path& out) {
    std::vector<std::string> a = args;
    a.push_back("--out");
    a.push_back(out.string());
    return a;
  };
  pid_t child = test::spawn(with_out(killed));
  bool checkpointed = test::wait_for_file(killed / "checkpoint" / "trainer.json", 120.0);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  REQUIRE(checkpointed);
  CHECK_FALSE(fs::exists(killed / "result.json"));
  CHECK(test::run(with_out(killed)) == 0);
  CHECK(test::run(with_out(whole)) == 0);
  nlohmann::json a = test::read_json(killed / "result.json"), b = test::read_json(whole / "result.json");
  CHECK(a["status"] == "ok");
  CHECK(test::without_timings(a) == test::without_timings(b));
  CHECK(test::line_count(killed / "curve.csv") == test::line_count(whole / "curve.csv"));
}

// A full disk, simulated by a file-size limit (setrlimit works without root
// and everywhere): the checkpoint's replay file cannot be written, the run
// fails with a message naming the file, and result.json (small) says why.
TEST_CASE("a disk that fills up fails the run with a clear error") {
  const char* bin = std::getenv("REVOLVEC_BIN");
  REQUIRE_MESSAGE(bin, "set REVOLVEC_BIN to the revolvec binary");
  fs::path out = test::scratch("rl_full_disk");
  std::string cmd = "trap '' XFSZ; ulimit -f 256; exec '" + std::string(bin) + "' train '" +
                    (test::source_dir() / "envs/loop/expert.rv").string() + "' --steps 3000 --seed 1 --out '" +
                    out.string() + "' --set checkpoint_every=500 --set eval_episodes=1 >/dev/null 2>&1";
  int status = test::run({"/bin/sh", "-c", cmd});
  CHECK(status == 1);
  nlohmann::json r = test::read_json(out / "result.json");
  CHECK(r["status"] == "failed");
  std::string error = r.value("error", "");
  MESSAGE("error: " << error);
  CHECK(error.find("cannot write") != std::string::npos);
  CHECK(error.find("disk full") != std::string::npos);
  CHECK_FALSE(fs::exists(out / "checkpoint.new" / "trainer.json"));  // no half checkpoint taken for whole
}

}  // namespace
}  // namespace rv::rl
