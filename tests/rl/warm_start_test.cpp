// The warm start's pieces: the transition log (ring, file, merging), the
// relabelling (equal to the online reward, the non-finite policy applied),
// and trainings that keep their experience and children that start from it.
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "envs/registry.h"
#include "rl/relabel.h"
#include "rl/trainer.h"
#include "rl/transition_log.h"
#include "rl/warm_start.h"
#include "runtime/reward_evaluator.h"
#include "tests/rl/rl_test_support.h"

namespace rv::rl {
namespace {

namespace fs = std::filesystem;

// A log of `n` transitions whose every field is its index.
TransitionLog numbered(std::size_t capacity, std::size_t n, double offset = 0) {
  TransitionLog log(capacity, 2, 1, 3);
  for (std::size_t i = 0; i < n; ++i) {
    auto v = static_cast<float>(i + offset);
    std::vector<float> obs{v, v}, next{v + 1, v + 1};
    std::vector<double> act{v}, slots{v, 2.0 * v, -v};
    log.add(obs, act, next, i % 3 == 0, slots);
  }
  return log;
}

TEST_CASE("transition log: a ring that keeps the newest, oldest first") {
  TransitionLog log = numbered(4, 10);
  REQUIRE(log.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) {
    CHECK(log.obs(k)[0] == static_cast<float>(6 + k));
    CHECK(log.slots(k)[1] == 2.0 * static_cast<double>(6 + k));
    CHECK(log.terminated(k) == ((6 + k) % 3 == 0));
  }
  CHECK(TransitionLog::bytes_per_transition(2, 1, 3) == 2 * 2 * 4 + 8 + 1 + 3 * 8);
}

TEST_CASE("transition log: the file round-trips, and damaged files are named errors") {
  fs::path dir = test::scratch("warm_log_file");
  fs::create_directories(dir);
  TransitionLog log = numbered(8, 11);
  std::string path = (dir / "t.bin").string();
  log.save(path, "loop");
  std::string task;
  TransitionLog back = TransitionLog::load(path, task);
  CHECK(task == "loop");
  REQUIRE(back.size() == log.size());
  for (std::size_t k = 0; k < log.size(); ++k) {
    CHECK(back.obs(k)[1] == log.obs(k)[1]);
    CHECK(back.next_obs(k)[0] == log.next_obs(k)[0]);
    CHECK(back.action(k)[0] == log.action(k)[0]);
    CHECK(back.terminated(k) == log.terminated(k));
    CHECK(back.slots(k)[2] == log.slots(k)[2]);
  }
  CHECK(fs::file_size(path) == 8 + 6 * 8 + 4 + 8 * TransitionLog::bytes_per_transition(2, 1, 3));
  fs::resize_file(path, fs::file_size(path) - 5);
  CHECK_THROWS_WITH(TransitionLog::load(path, task), doctest::Contains("truncated or damaged"));
  std::ofstream(dir / "other.bin") << "not a log at all";
  CHECK_THROWS_WITH(TransitionLog::load((dir / "other.bin").string(), task), doctest::Contains("not a transition log"));
  CHECK_THROWS_WITH(TransitionLog::load((dir / "none.bin").string(), task), doctest::Contains("does not exist"));
}

TEST_CASE("merging parents: equal shares of the newest, interleaved; a short parent leaves its share") {
  TransitionLog a = numbered(100, 10, 0), b = numbered(100, 3, 1000);
  TransitionLog m = merge_logs({a, b}, 8);
  REQUIRE(m.size() == 8);  // b's 3, and a's newest 5
  std::vector<float> firsts;
  for (std::size_t k = 0; k < m.size(); ++k) firsts.push_back(m.obs(k)[0]);
  CHECK(firsts == std::vector<float>{5, 6, 7, 1000, 8, 1001, 9, 1002});
  TransitionLog even = merge_logs({a, numbered(100, 10, 1000)}, 4);
  std::vector<float> got;
  for (std::size_t k = 0; k < even.size(); ++k) got.push_back(even.obs(k)[0]);
  CHECK(got == std::vector<float>{8, 1008, 9, 1009});
  CHECK_THROWS_WITH(merge_logs({a, TransitionLog(4, 3, 1, 3)}, 4), doctest::Contains("different shapes"));
}

// Random driving on the loop, each step's reward taken online by the
// trainer's evaluator; the same steps relabelled in chunks must agree.
TEST_CASE("relabelling gives the reward the program gives online") {
  test::Program p = test::program_from_file("envs/loop/expert.rv");
  CompiledReward reward = compile_reward(p.checked());
  RewardEvaluator online(reward);
  std::unique_ptr<envs::Env> env = envs::make_env("loop");
  TransitionLog log(5000, env->observation_size(), 1, env->variable_count());
  std::vector<double> expected;
  Rng rng(3);
  env->reset(1);
  for (int k = 0; k < 1500; ++k) {
    std::vector<float> obs(env->observation().begin(), env->observation().end());
    std::vector<double> action{static_cast<double>(rng.below(env->action_space().n))};
    envs::StepResult r = env->step(action);
    expected.push_back(online.step(env->variables()));
    std::vector<float> next(env->observation().begin(), env->observation().end());
    log.add(obs, action, next, r.terminated, env->variables());
    if (r.done()) env->reset(static_cast<uint64_t>(k) + 2);
  }
  Relabelled out = relabel(log, reward, {}, 64);  // many chunks, the last one partial
  REQUIRE(out.totals.size() == expected.size());
  // The batch entry's vector exp is within 4 ulp of the libm the step entry
  // calls (docs/runtime.md), so a total may move in its last bits: measured,
  // at most 2.2e-16 on these steps, 32 of 1500 totals not bit-equal.
  double worst = 0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    worst = std::max(worst, std::fabs(out.totals[k] - expected[k]) / std::max(1.0, std::fabs(expected[k])));
  }
  MESSAGE("largest relative difference from the online reward: " << worst);
  CHECK(worst <= 1e-14);
  CompiledReward exact = compile_reward(p.checked(), {OptLevel::O2, false});
  Relabelled scalar_math = relabel(log, exact, {}, 64);
  CHECK(scalar_math.totals == expected);  // without vector math: bit for bit
  CHECK(out.replaced == 0);
}

TEST_CASE("relabelling applies the non-finite policy as online, naming the transition under `error`") {
  test::Program p = test::program_from_text(
      "reward r for loop(speed: float) {\n    component c = 1.0 / (speed - speed)\n}\n");
  CompiledReward reward = compile_reward(p.checked());
  std::unique_ptr<envs::Env> env = envs::make_env("loop");
  env->reset(1);
  TransitionLog log(10, env->observation_size(), 1, env->variable_count());
  std::vector<float> obs(env->observation().begin(), env->observation().end());
  for (int k = 0; k < 5; ++k) log.add(obs, std::vector<double>{0.0}, obs, false, env->variables());
  Relabelled bounded = relabel(log, reward, {NonFinitePolicy::Bound, 7.0});
  CHECK(bounded.totals == std::vector<double>(5, 7.0));
  CHECK(bounded.replaced == 10);  // the total and the component, five times
  CHECK(relabel(log, reward, {NonFinitePolicy::Zero, 7.0}).totals == std::vector<double>(5, 0.0));
  CHECK_THROWS_WITH(relabel(log, reward, {NonFinitePolicy::Error, 1.0}),
                    doctest::Contains("is inf on inherited transition 1 of 5"));
}

// A parent on the loop task that keeps its transitions and networks.
fs::path trained_parent(const std::string& name, uint64_t keep_bytes = 1u << 30) {
  test::Program p = test::program_from_file("envs/loop/expert.rv");
  TrainConfig c = test::quick_dqn(800);
  c.warm_start.keep_bytes = keep_bytes;
  c.warm_start.keep_weights = true;
  fs::path out = test::scratch(name);
  TrainOutcome o = train(p.checked(), p.text, c, out.string());
  REQUIRE_MESSAGE(o.ok, o.error);
  return out;
}

TrainConfig warm_child(WarmStart mode, const fs::path& parent) {
  TrainConfig c = test::quick_dqn(300);
  c.seed = 2;
  c.warm_start.mode = mode;
  c.warm_start.refit_updates = 50;
  c.warm_from = {parent.string()};
  return c;
}

const char* kSpeedOnly = "reward fast for loop(speed: float) {\n    component v = speed / 10.0\n}\n";

TEST_CASE("a training keeps its newest transitions within keep_bytes, and its networks") {
  fs::path whole = trained_parent("warm_keep_whole");
  std::string task;
  TransitionLog log = TransitionLog::load((whole / kTransitionsFile).string(), task);
  CHECK(task == "loop");
  CHECK(log.size() == 800);
  CHECK(fs::exists(whole / kWeightsDir / "a.pt"));
  std::size_t per = TransitionLog::bytes_per_transition(log.obs_dim(), log.act_dim(), log.slot_count());
  fs::path bounded = trained_parent("warm_keep_bounded", 100 * per + per / 2);
  TransitionLog newest = TransitionLog::load((bounded / kTransitionsFile).string(), task);
  REQUIRE(newest.size() == 100);
  for (std::size_t k = 0; k < 100; ++k) CHECK(newest.obs(k)[0] == log.obs(700 + k)[0]);  // same seed, same run
  // the stored transitions follow each other within episodes
  std::size_t chained = 0;
  for (std::size_t k = 0; k + 1 < log.size(); ++k) chained += log.next_obs(k)[0] == log.obs(k + 1)[0];
  CHECK(chained >= log.size() - 60);  // all but the episode ends
}

TEST_CASE("a warm-started child inherits and relabels its parent's replay, and says so") {
  fs::path parent = trained_parent("warm_parent");
  test::Program child = test::program_from_text(kSpeedOnly);
  for (WarmStart mode : {WarmStart::Replay, WarmStart::ReplayWeights}) {
    CAPTURE(warm_start_name(mode));
    fs::path out = test::scratch(std::string("warm_child_") + (mode == WarmStart::Replay ? "r" : "rw"));
    TrainOutcome o = train(child.checked(), child.text, warm_child(mode, parent), out.string());
    REQUIRE_MESSAGE(o.ok, o.error);
    nlohmann::json w = test::read_json(out / "result.json")["warm_start"];
    CHECK(w["mode"] == warm_start_name(mode));
    CHECK(w["transitions"] == 800);
    CHECK(w["parents"][0] == parent.string());
    CHECK(w["refit_updates"] == (mode == WarmStart::ReplayWeights ? 50 : 0));
    CHECK(test::read_json(out / "result.json")["steps"] == 300);
    // updates began at once: every train_every-th step of 300, plus the re-fit
    std::size_t updates = test::read_json(out / "result.json")["updates"].get<std::size_t>();
    CHECK(updates == 60 + (mode == WarmStart::ReplayWeights ? 50 : 0));
  }
}

TEST_CASE("a warm start is deterministic, and a crossover child merges both parents") {
  fs::path a = trained_parent("warm_det_parent");
  test::Program child = test::program_from_text(kSpeedOnly);
  TrainConfig c = warm_child(WarmStart::Replay, a);
  c.warm_from.push_back(a.string());  // the same parent twice: twice the transitions
  fs::path x = test::scratch("warm_det_x"), y = test::scratch("warm_det_y");
  REQUIRE(train(child.checked(), child.text, c, x.string()).ok);
  REQUIRE(train(child.checked(), child.text, c, y.string()).ok);
  nlohmann::json rx = test::read_json(x / "result.json"), ry = test::read_json(y / "result.json");
  CHECK(rx["warm_start"]["transitions"] == 1600);
  rx["warm_start"].erase("relabel_seconds"), rx["warm_start"].erase("seconds");
  ry["warm_start"].erase("relabel_seconds"), ry["warm_start"].erase("seconds");
  CHECK(test::without_timings(rx) == test::without_timings(ry));
}

TEST_CASE("warm starts that cannot work fail with the reason") {
  fs::path parent = trained_parent("warm_bad_parent");
  test::Program child = test::program_from_text(kSpeedOnly);
  auto failure = [&](TrainConfig c, const std::string& name) {
    fs::path out = test::scratch(name);
    TrainOutcome o = train(child.checked(), child.text, c, out.string());
    CHECK_FALSE(o.ok);
    CHECK(test::read_json(out / "result.json")["status"] == "failed");
    return o.error;
  };
  TrainConfig no_parent = warm_child(WarmStart::Replay, parent);
  no_parent.warm_from.clear();
  CHECK(failure(no_parent, "warm_no_parent").find("needs the parent's training directory") != std::string::npos);
  TrainConfig cold = test::quick_dqn(100);
  cold.warm_from = {parent.string()};
  CHECK(failure(cold, "warm_cold_from").find("--warm-from needs warm_start.mode") != std::string::npos);
  fs::path empty = test::scratch("warm_empty_parent");
  CHECK(failure(warm_child(WarmStart::Replay, empty), "warm_missing").find("transitions.bin does not exist") !=
        std::string::npos);
  fs::remove_all(parent / kWeightsDir);
  CHECK(failure(warm_child(WarmStart::ReplayWeights, parent), "warm_no_weights").find("kept no weights/") !=
        std::string::npos);
  test::Program pendulum = test::program_from_file("envs/pendulum/expert.rv");
  TrainConfig other = test::quick_sac(100);
  other.warm_start.mode = WarmStart::Replay;
  other.warm_from = {parent.string()};
  fs::path out = test::scratch("warm_other_task");
  TrainOutcome o = train(pendulum.checked(), pendulum.text, other, out.string());
  CHECK_FALSE(o.ok);
  CHECK(o.error.find("its transitions are of task `loop`, this training's is `pendulum`") != std::string::npos);
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A warm child that itself keeps transitions, killed with SIGKILL after a
// checkpoint and run again, ends as the uninterrupted child does: the same
// result and the same transitions for its own children.
TEST_CASE("a killed warm-started training resumes and ends as if never interrupted") {
  const char* bin = std::getenv("REVOLVEC_BIN");
  REQUIRE_MESSAGE(bin, "set REVOLVEC_BIN to the revolvec binary");
  fs::path parent = trained_parent("warm_kill_parent");
  fs::path killed = test::scratch("warm_killed"), whole = test::scratch("warm_whole");
  auto args = [&](const fs::path& out) {
    return std::vector<std::string>{bin, "train", (test::source_dir() / "envs/loop/expert.rv").string(),
                                    "--steps", "5000", "--seed", "5", "--warm-from", parent.string(),
                                    "--set", "warm_start.mode=replay+weights", "--set", "warm_start.refit_updates=20",
                                    "--set", "warm_start.keep_bytes=100000000", "--set", "checkpoint_every=500",
                                    "--set", "eval_episodes=2", "--out", out.string()};
  };
  pid_t child = test::spawn(args(killed));
  bool checkpointed = test::wait_for_file(killed / "checkpoint" / "trainer.json", 120.0);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  REQUIRE(checkpointed);
  CHECK_FALSE(fs::exists(killed / "result.json"));
  CHECK(test::run(args(killed)) == 0);
  CHECK(test::run(args(whole)) == 0);
  nlohmann::json a = test::read_json(killed / "result.json"), b = test::read_json(whole / "result.json");
  CHECK(a["warm_start"]["transitions"] == 800);
  for (nlohmann::json* r : {&a, &b}) (*r)["warm_start"].erase("relabel_seconds"), (*r)["warm_start"].erase("seconds");
  CHECK(test::without_timings(a) == test::without_timings(b));
  CHECK(file_bytes(killed / kTransitionsFile) == file_bytes(whole / kTransitionsFile));
}

}  // namespace
}  // namespace rv::rl
