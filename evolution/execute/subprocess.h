// Running a short command and capturing what it prints: the slurm executor
// talks to the cluster through sbatch, squeue and scancel, each a program
// that either answers within seconds or is stuck on an unreachable
// controller. `run_command` never waits longer than its timeout (the child
// is killed then) and tells a command that does not exist apart from one
// that failed, so the caller can say "install slurm-client" instead of
// "exit status 127".
#pragma once

#include <string>
#include <vector>

namespace rv::evo {

struct CommandResult {
  bool started = false;    // false: not found or not executable (see `error`)
  bool timed_out = false;  // killed after the timeout
  int exit_code = -1;      // exit status; -1 when signalled or not started
  std::string out, err;    // what it wrote on stdout and stderr
  std::string error;       // why it did not start

  bool ok() const { return started && !timed_out && exit_code == 0; }
  // "exit status 1: <first line of stderr>", "not found", "timed out after 30 s".
  std::string describe() const;
};

// Runs argv[0] (searched on PATH) with stdin from /dev/null.
CommandResult run_command(const std::vector<std::string>& argv, double timeout_seconds);

}  // namespace rv::evo
