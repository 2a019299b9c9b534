// Helpers for the evolution tests: temporary run directories, a run
// configuration that trains with the fake trainer, and running a whole
// evolution in-process.
#pragma once

#include <string>
#include <vector>

#include "evolution/run/config.h"
#include "evolution/run/evolution_loop.h"

namespace rv::evo::test {

// A fresh empty directory under the build tree (removed first if present).
std::string temp_dir(const std::string& name);

// A small run on `env` whose trainings are the fake trainer's.
RunConfig fake_run_config(const std::string& env = "loop", int generations = 3, int individuals = 4);
// An LLM endpoint at `url` (a fake server) with short timeouts and
// backoffs, no key, model "fake".
LlmSection fake_llm(const std::string& url);
// fake_run_config with the LLM operator against `url`.
RunConfig fake_llm_run_config(const std::string& url, const std::string& env, int generations, int individuals);
std::vector<std::string> fake_trainer_command();

// Creates the run in `dir` and evolves it to the end; returns how it ended.
LoopEnd evolve(const RunConfig& c, const std::string& dir, const std::atomic<bool>* stop = nullptr);
// The canonical dump of the run database in `dir`.
std::string dump(const std::string& dir);

// Runs a command (argv[0] found on PATH or given as a path) with extra
// environment variables; returns its exit code and what it printed on
// stdout and stderr together.
struct CommandOutput {
  int exit_code = -1;
  std::string output;
};
CommandOutput run_command(const std::vector<std::string>& argv, const std::vector<std::string>& env = {});

const char* revolvec_binary();
const char* fake_trainer_binary();

}  // namespace rv::evo::test
