// Trainings as child processes of the loop, at most `slots` at a time.
//
// Each child runs in its own process group (a timeout kills the trainer and
// everything it spawned), with stdout and stderr appended to the job's log,
// stdin from /dev/null, and PR_SET_PDEATHSIG so it dies with a killed loop:
// a resumed run trains in-flight individuals again in a fresh directory, and
// no orphan writes into the run afterwards. Jobs beyond the slots wait in a
// FIFO queue.
#pragma once

#include <deque>
#include <optional>
#include <sys/types.h>
#include <unordered_map>

#include "evolution/execute/executor.h"

namespace rv::evo {

class LocalExecutor : public Executor {
 public:
  explicit LocalExecutor(int slots);
  ~LocalExecutor() override;

  std::string name() const override { return "local"; }
  std::string dry_run(std::span<const TrainingJob> jobs) const override;
  std::vector<std::string> submit(std::span<const TrainingJob> jobs) override;
  bool reattach(const TrainingJob& job, const std::string& handle) override;
  std::vector<JobEnd> poll(std::chrono::milliseconds wait) override;
  std::size_t active() const override { return queue_.size() + running_.size(); }
  std::size_t running() const override { return running_.size(); }
  void cancel_all() override;

 private:
  struct Running {
    TrainingJob job;
    pid_t pid = 0;
    std::chrono::steady_clock::time_point started;
    bool timed_out = false;
  };
  void start_queued(std::vector<JobEnd>& ended);
  std::optional<JobEnd> start(const TrainingJob& job);
  void enforce_timeouts();
  void reap(std::vector<JobEnd>& ended);

  int slots_;
  std::deque<TrainingJob> queue_;
  std::unordered_map<pid_t, Running> running_;
};

}  // namespace rv::evo
