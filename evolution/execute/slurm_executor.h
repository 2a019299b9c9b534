// Trainings as tasks of Slurm job arrays: each `submit` (a generation, or
// one retry) becomes one array whose script (slurm_script.h) is kept in
// RUN/slurm/. States come from squeue every executor.poll_seconds
// (slurm_state.h: no slurmdbd needed); in between, the exit files the tasks
// write into the shared run directory are looked for four times a second
// (at every poll when poll_seconds is shorter), so a training that returns
// is noticed at once without asking the controller more often.
//
// What survives the loop: tasks keep running when the loop is killed. The
// handle "slurm:JOBID_TASK" goes into the run database, and before sbatch
// runs each task's directory gets a slurm-job file naming the array (then
// its id), so `--resume` reattaches to a task still queued, running or just
// finished, even one submitted an instant before the kill, instead of
// submitting it again. `cancel_all` (Ctrl-C) cancels the arrays; the
// destructor does not.
//
// Failures: a task that ended on its own (exit status, signal, time limit,
// cancellation, out of memory) is reported to the loop, which reads
// result.json and retries per training.retries. A task the cluster lost
// (NODE_FAIL, BOOT_FAIL, preemption, or vanished without an exit status) is
// resubmitted into the same, emptied directory up to executor.resubmissions
// times first. A task that Slurm calls COMPLETED but whose directory shows
// no exit file yet (a shared filesystem's caches) is given
// kResultGraceSeconds before it is reported.
#pragma once

#include <chrono>
#include <map>
#include <optional>

#include "evolution/execute/executor.h"
#include "evolution/execute/slurm_script.h"
#include "evolution/execute/slurm_state.h"

namespace rv::evo {

struct SlurmSettings {
  ExecutorSection executor;
  int threads = 1;                // training.threads
  double timeout_seconds = 86400; // training.timeout_seconds
  std::string run_dir;            // the run directory (shared by every node)
  std::string run_name;           // part of every job name
  std::string revolvec;           // the binary the tasks run (the probe checks it)
};

class SlurmExecutor : public Executor {
 public:
  static constexpr double kResultGraceSeconds = 30;
  static constexpr std::chrono::milliseconds kExitFileInterval{250};

  explicit SlurmExecutor(SlurmSettings settings);

  std::string name() const override { return "slurm"; }
  std::string prepare() override;
  std::string dry_run(std::span<const TrainingJob> jobs) const override;
  std::vector<std::string> submit(std::span<const TrainingJob> jobs) override;
  bool reattach(const TrainingJob& job, const std::string& handle) override;
  std::vector<JobEnd> poll(std::chrono::milliseconds wait) override;
  std::size_t active() const override { return tasks_.size(); }
  std::size_t running() const override;
  void cancel_all() override;

 private:
  using Clock = std::chrono::steady_clock;
  struct Task {
    TrainingJob job;
    int64_t array_job = 0;
    int index = 0;
    std::string job_name;
    int resubmissions = 0;
    bool running = false;
    Clock::time_point submitted;
    std::optional<Clock::time_point> completed_without_exit_file;
  };
  std::string work_dir() const;
  std::string new_job_name() const;
  int64_t sbatch(const SlurmArray& array);
  std::vector<std::string> start_array(std::vector<TrainingJob> jobs, int resubmissions);
  std::optional<std::vector<SlurmTaskState>> query(const std::vector<int64_t>& arrays, const std::string& name = "");
  void refresh(std::vector<JobEnd>& ended);
  void collect_exit_files(std::vector<JobEnd>& ended);
  bool settle(Task& t, const TaskVerdict& v, std::vector<JobEnd>& ended, std::vector<Task>& lost);
  void resubmit(std::vector<Task> lost, std::vector<JobEnd>& ended);
  JobEnd end_of(const Task& t, const TaskVerdict& v) const;
  std::optional<int64_t> find_array(const TrainingJob& job, const std::string& handle, int& index);

  SlurmSettings s_;
  std::vector<Task> tasks_;
  Clock::time_point next_query_{}, next_look_{};
  int failed_queries_ = 0;
};

}  // namespace rv::evo
