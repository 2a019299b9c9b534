// Where trainings run. The loop hands an executor the trainings of a
// generation and collects their ends; an executor never decides whether a
// training succeeded (the loop reads the result file for that), it only
// says how the process ended. Trainings are separate processes, so a crash,
// a hang or a NaN in one fails that individual and not the run.
//
// The local executor (local_executor.h) runs up to `slots` at once on this
// machine. The Slurm executor (slurm_executor.h) sends each batch as one
// job array; its handles are stored in the run database, and `reattach`
// lets a resumed loop pick up jobs still queued or running instead of
// submitting them twice.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "evolution/run/config.h"

namespace rv::evo {

struct TrainingJob {
  int64_t individual = 0;
  std::vector<std::string> argv;  // the rendered training command
  std::string out_dir;            // where result.json will be (exists, empty)
  std::string log_path;           // stdout and stderr of the training
  double timeout_seconds = 0;     // wall-clock limit (0: none)
  int64_t evaluation = 0;         // the evaluations row it serves (0: the individual's own training)
};

enum class EndKind {
  Exited,     // the process exited; see exit_code
  Signalled,  // killed by a signal (exit_code holds the signal number)
  TimedOut,   // killed by the executor after timeout_seconds
  Lost,       // the executor lost track of it (cluster node failure, vanished job)
  NotStarted  // could not be started (message says why)
};

struct JobEnd {
  int64_t individual = 0;
  EndKind kind = EndKind::Exited;
  int exit_code = 0;
  std::string message;  // a human-readable account ("exit status 3", "killed by signal 9", ...)
  double wall_seconds = 0;
  int64_t evaluation = 0;  // the job's TrainingJob::evaluation
};

// How `job` ended.
inline JobEnd job_end(const TrainingJob& job, EndKind kind, int exit_code, std::string message, double wall) {
  return {job.individual, kind, exit_code, std::move(message), wall, job.evaluation};
}

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::string name() const = 0;

  // Checks, before the first generation, that trainings can run (the Slurm
  // executor submits a probe job). Throws with what is wrong; returns a line
  // for the user ("" when there is nothing to say).
  virtual std::string prepare() { return ""; }
  // What `submit(jobs)` would start, for `revolvec evolve --dry-run`.
  virtual std::string dry_run(std::span<const TrainingJob> jobs) const = 0;

  // Starts (or queues) the jobs. Returns one handle per job, in order, to be
  // stored with the individual ("" when there is nothing to reattach to).
  virtual std::vector<std::string> submit(std::span<const TrainingJob> jobs) = 0;
  // After a restart: takes over a job submitted by an earlier process with
  // `handle`. False when it is gone; the loop then trains it again.
  virtual bool reattach(const TrainingJob& job, const std::string& handle) = 0;
  // Jobs that ended since the last call; waits up to `wait` for the first.
  virtual std::vector<JobEnd> poll(std::chrono::milliseconds wait) = 0;
  // Jobs submitted or reattached that have not ended.
  virtual std::size_t active() const = 0;
  // Jobs running now (the rest of `active` are queued).
  virtual std::size_t running() const = 0;
  // Stops every job (the loop calls it when it is interrupted).
  virtual void cancel_all() = 0;
};

// The executor `config.executor.kind` names, for the run in `run_dir`;
// `revolvec` is the binary the trainings run.
std::unique_ptr<Executor> make_executor(const RunConfig& config, const std::string& run_dir,
                                        const std::string& revolvec);

// "{revolvec}", "{program}", "{env}", "{steps}", "{seed}", "{out}",
// "{threads}", "{individual}" in each argument of `command` replaced. An
// argument that is exactly "{warm_start}" becomes the warm-start arguments
// (zero or more: --warm-from DIR, --set warm_start.*=...).
// {task} (and its old name {env}) is what names the task to a trainer: a
// built-in task's name, or a task folder's absolute path.
struct CommandValues {
  std::string revolvec, program, task, out;
  int64_t steps = 0, individual = 0;
  uint64_t seed = 0;
  int threads = 1;
  std::vector<std::string> warm_start;
};
std::vector<std::string> render_command(const std::vector<std::string>& command,
                                        const CommandValues& values);

}  // namespace rv::evo
