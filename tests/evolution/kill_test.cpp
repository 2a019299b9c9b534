// kill -9 at several points of a small run, then `revolvec evolve --resume`:
// the final database equals the one of an uninterrupted run.
#include <doctest/doctest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "evolution/run/run_dir.h"
#include "support.h"

using namespace rv::evo;
using namespace rv::evo::test;

namespace {

pid_t spawn(const std::vector<std::string>& args) {
  pid_t pid = fork();
  if (pid == 0) {
    setenv("REVOLVEC_FAKE_SLEEP_MS", "40", 1);
    int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Kills `revolvec evolve` on `c` at several points and resumes it until it
// finishes; its database must equal the one of an uninterrupted run.
void kill_and_resume(const RunConfig& c, const std::string& name) {
  std::string reference = temp_dir(name + "_reference");
  REQUIRE(evolve(c, reference) == LoopEnd::Finished);
  std::string work = temp_dir(name + "_work");
  std::string config = work + "/config.toml";
  write_file_atomic(config, config_to_toml(c));
  std::string dir = work + "/run";
  std::vector<std::string> start{revolvec_binary(), "evolve", config, "--run-dir", dir, "--plain"};
  std::vector<std::string> resume{revolvec_binary(), "evolve", "--resume", dir, "--plain"};
  int kills = 0, status = 0;
  bool finished = false;
  const int delays_ms[] = {60, 150, 250, 350, 500, 700, 900};
  for (int round = 0; round < 20 && !finished; ++round) {
    bool created = std::filesystem::exists(dir + "/run.db");  // a kill may come before the run exists
    pid_t pid = spawn(created ? resume : start);
    int delay = round < 7 ? delays_ms[round] : 100000;
    auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(delay);
    bool exited = false;
    while (std::chrono::steady_clock::now() < deadline) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!exited) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      ++kills;
      continue;
    }
    REQUIRE_MESSAGE(WIFEXITED(status), "revolvec died by itself");
    REQUIRE(WEXITSTATUS(status) == 0);
    finished = true;
  }
  CHECK(finished);
  CHECK(kills >= 3);
  CHECK(dump(dir) == dump(reference));
}

}  // namespace

TEST_CASE("kill -9 at several points, then resume: the same final database") {
  kill_and_resume(fake_run_config("loop", 3, 4), "kill");
}

TEST_CASE("kill -9 with fitness seeds and a final re-evaluation, then resume: the same final database") {
  RunConfig c = fake_run_config("loop", 2, 3);
  c.training.seeds_per_individual = 2;
  c.run.final_top_k = 2;
  c.run.final_evaluation_seeds = 3;
  kill_and_resume(c, "kill_seeds");
}

TEST_CASE("kill -9 with warm-started children, then resume: the same final database") {
  RunConfig c = fake_run_config("loop", 3, 4);
  c.training.warm_start = "replay+weights";
  c.training.warm_start_steps = 300;
  kill_and_resume(c, "kill_warm");
}
