// The evolution subcommands of the `revolvec` binary (cmd_evolve.cpp,
// cmd_runs.cpp), kept apart from commands.h so the evolution issue adds
// its commands without touching the others.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rv::cli {

struct EvolveArgs {
  std::optional<std::string> config;   // CONFIG.toml (not with --resume)
  std::vector<std::string> set;        // --set section.key=value
  std::optional<std::string> resume;   // --resume RUN
  std::optional<std::string> run_dir;  // --run-dir DIR instead of run.directory/run.name
  bool plain = false;                  // --plain: periodic lines even on a terminal
  double interval = 5;                 // seconds between plain progress lines
  bool dry_run = false;                // --dry-run: print what the first generation would submit
};
int run_evolve(const EvolveArgs& args);
void print_run_keys();  // evolve --help-config

struct RunsArgs {
  std::string action;                  // list | show | best | lineage | close-round
  std::string run;                     // RUN (list: the directory holding runs)
  std::optional<int64_t> individual;   // lineage: of this individual (default: the best)
  std::optional<std::string> emit;     // best --emit FILE ("-" for stdout)
  bool json = false;                   // show --json
};
int run_runs(const RunsArgs& args);

struct LlmPingArgs {
  std::optional<std::string> config;   // a run configuration (its [llm] table is used)
  std::vector<std::string> set;        // --set llm.key=value
};
int run_llm_ping(const LlmPingArgs& args);

// `revolvec diff --run RUN A B`: two individuals of a run.
int run_diff_individuals(const std::string& run, int64_t a, int64_t b, bool json, bool color);

}  // namespace rv::cli
