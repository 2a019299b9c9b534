#include "tests/rl/rl_test_support.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "envs/schemas.h"

namespace rv::test {

std::filesystem::path source_dir() { return REVOLVEC_SOURCE_DIR; }

std::filesystem::path scratch(const std::string& name) {
  std::filesystem::path p = std::filesystem::temp_directory_path() / ("revolvec_test_" + name);
  std::filesystem::remove_all(p);
  return p;
}

Program program_from_text(const std::string& text) {
  Program p{text, check_text("test.rv", text, envs::builtin_schemas())};
  if (!p.result.checked) throw std::runtime_error("test program does not check:\n" + text);
  return p;
}

Program program_from_file(const std::string& relative_path) {
  std::ifstream in(source_dir() / relative_path);
  std::stringstream s;
  s << in.rdbuf();
  return program_from_text(s.str());
}

rl::TrainConfig quick_sac(uint64_t steps) {
  rl::TrainConfig c;
  c.steps = steps;
  c.seed = 1;
  c.eval_episodes = 2;
  c.record_episodes = 1;
  c.log_every = 100;
  c.sac.hidden = {32, 32};
  c.sac.batch_size = 32;
  c.sac.learning_starts = 50;
  c.sac.buffer_size = 10000;
  return c;
}

rl::TrainConfig quick_dqn(uint64_t steps) {
  rl::TrainConfig c;
  c.steps = steps;
  c.seed = 1;
  c.eval_episodes = 2;
  c.record_episodes = 1;
  c.log_every = 250;
  c.dqn.learning_starts = 200;
  c.dqn.buffer_size = 5000;
  return c;
}

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  return nlohmann::json::parse(in);
}

nlohmann::json without_timings(nlohmann::json r) {
  for (const char* k : {"steps_per_second", "wall_seconds", "blas_gflops", "time_breakdown"}) r.erase(k);
  return r;
}

std::size_t line_count(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

pid_t spawn(const std::vector<std::string>& argv) {
  pid_t pid = fork();
  if (pid == 0) {
    int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  return pid;
}

int run(const std::vector<std::string>& argv) {
  pid_t pid = spawn(argv);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool wait_for_file(const std::filesystem::path& p, double seconds) {
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (std::filesystem::exists(p)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

}  // namespace rv::test
