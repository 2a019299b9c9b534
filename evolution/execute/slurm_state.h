// What Slurm says about the tasks of a job array, and what that means for a
// training. The slurm executor runs without slurmdbd (no sacct), so it reads
// task states from the controller, which keeps finished jobs for MinJobAge
// seconds:
//   squeue -h -r -t all -j ID,... -O <kSqueueFields>
// (one line per task, pending ones too; exit_code is the raw wait status),
// or `scontrol show job -o ID` (one line per task, but pending tasks grouped
// as ArrayTaskId=3-7%2). Both parse into SlurmTaskState; `judge` maps a
// state (or its absence) to a verdict the executor acts on. A task that
// vanished from the listings is not assumed done: only the exit file its
// batch script writes counts, and the loop still insists on result.json.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "evolution/execute/executor.h"

namespace rv::evo {

// The squeue --Format the executor asks for ("|" after each field).
inline constexpr const char* kSqueueFields =
    "JobArrayID:|,ArrayJobID:|,ArrayTaskID:|,State:|,Reason:|,exit_code:|,NodeList:|";

// The exit status of a batch script that found it cannot write the task's
// directory (the run directory is not shared with that node).
inline constexpr int kCannotWriteStatus = 97;

struct SlurmTaskState {
  int64_t array_job = 0;   // the array's job id (what sbatch printed)
  int task = -1;           // the array task index
  std::string state;       // PENDING, RUNNING, COMPLETED, FAILED, TIMEOUT, CANCELLED, NODE_FAIL, ...
  std::string reason;      // Resources, NonZeroExitCode, TimeLimit, ...
  int exit_code = 0;       // the program's exit status (0 when it was signalled)
  int signal = 0;          // the signal that ended it (0 when it exited)
  std::string node;        // where it ran ("" while pending)
};

// Lines of `squeue ... -O kSqueueFields`; lines that do not parse (a
// non-array job, a header) are skipped.
std::vector<SlurmTaskState> parse_squeue(std::string_view text);
// Lines of `scontrol show job -o`; grouped pending tasks are expanded.
std::vector<SlurmTaskState> parse_scontrol(std::string_view text);
// "3", "0-7", "1,4-6", "0-15%4" (the throttle is ignored); {} when malformed.
std::vector<int> expand_task_ids(std::string_view spec);
// squeue's exit_code (a wait status: code << 8, or the signal number).
void split_wait_status(int status, int& exit_code, int& signal);

enum class TaskPhase {
  Active,  // queued or running: ask again later
  Ended,   // finished in a way that is the training's own (see `end`)
  Lost     // the cluster lost it (node failure, preemption, vanished): resubmit
};

struct TaskVerdict {
  TaskPhase phase = TaskPhase::Active;
  EndKind kind = EndKind::Exited;  // when Ended
  int code = 0;                    // exit status or signal number
  std::string message;             // for the individual's error and the log
};

// `state`: the task's record, or nullopt when no listing has it.
// `exit_file`: the status the batch script wrote into the task's directory
// when the training returned (nullopt: no such file). `started`: the
// script's first line is in the training log (false: it never ran there,
// e.g. a node that cannot see the run directory fails the launch).
TaskVerdict judge(const std::optional<SlurmTaskState>& state, std::optional<int> exit_file, bool started = true);

}  // namespace rv::evo
