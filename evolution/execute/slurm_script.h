// The batch script of one job array: task i trains the i-th job's
// individual with the job's command line (the absolute path of the revolvec
// that runs the loop, so every node must have the same build at that path)
// and writes into the job's directory in the run directory. Every sbatch
// option is an #SBATCH line, so the script that `revolvec evolve --dry-run`
// prints, and the copy kept in RUN/slurm/, can be resubmitted by hand.
//
// The script appends the trainer's output to the job's train.log, then
// writes the trainer's exit status to DIR/slurm-exit (through a rename):
// the executor's evidence when the task's record has left the queue. A node
// that cannot write DIR exits with kCannotWriteStatus and says why on the
// array's own output file (RUN/slurm/NAME-TASK.out), which also receives
// Slurm's notes such as "CANCELLED ... DUE TO TIME LIMIT".
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "evolution/execute/executor.h"
#include "evolution/run/config.h"

namespace rv::evo {

struct SlurmArray {
  std::string job_name;   // unique per submission ("revolvec-<run>-<token>")
  std::string work_dir;   // RUN/slurm: the script and Slurm's output files
  std::vector<TrainingJob> tasks;  // task i runs tasks[i]
};

// The script for `array` with the sbatch options of `executor`. `threads`
// is training.threads (the default of cpus_per_task), `timeout_seconds`
// training.timeout_seconds (the default of time_limit).
std::string sbatch_script(const SlurmArray& array, const ExecutorSection& executor, int threads,
                          double timeout_seconds);

// The --time value: executor.time_limit, or the timeout in whole minutes
// (rounded up; Slurm has minute granularity).
std::string slurm_time_limit(const ExecutorSection& executor, double timeout_seconds);

// Slurm's output file of task `task` (the --output pattern, expanded).
std::string slurm_output_path(const SlurmArray& array, int task);
std::string slurm_output_path(const std::string& work_dir, const std::string& job_name, int task);

// Quotes `s` for bash: 'it'\''s'.
std::string shell_quote(std::string_view s);

// The files the script and the executor keep in a task's directory.
inline constexpr const char* kExitFile = "slurm-exit";  // the trainer's exit status
inline constexpr const char* kJobFile = "slurm-job";    // "JOBNAME TASK" before sbatch, "JOBID_TASK JOBNAME" after

}  // namespace rv::evo
