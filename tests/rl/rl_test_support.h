// Helpers for the training tests: programs, quick configurations, scratch
// directories, JSON results without their timing fields, child processes.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compiler/frontend.h"
#include "rl/train_config.h"

namespace rv::test {

std::filesystem::path source_dir();
std::filesystem::path scratch(const std::string& name);  // empty, under the temp dir

struct Program {
  std::string text;
  FrontendResult result;
  const checked::Program& checked() const { return *result.checked; }
};
Program program_from_file(const std::string& relative_path);
Program program_from_text(const std::string& text);

// Small, fast settings (the learning tests use their own).
rl::TrainConfig quick_sac(uint64_t steps);
rl::TrainConfig quick_dqn(uint64_t steps);

nlohmann::json read_json(const std::filesystem::path& p);
nlohmann::json without_timings(nlohmann::json result);
std::size_t line_count(const std::filesystem::path& p);

pid_t spawn(const std::vector<std::string>& argv);  // stdout/stderr to /dev/null
int run(const std::vector<std::string>& argv);      // exit status
bool wait_for_file(const std::filesystem::path& p, double seconds);

}  // namespace rv::test
