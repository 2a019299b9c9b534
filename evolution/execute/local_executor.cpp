#include "evolution/execute/local_executor.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

namespace rv::evo {

namespace {

// The start time of a process in clock ticks since boot (field 22 of
// /proc/PID/stat), to tell a recorded pid from a reused one; 0 when gone.
uint64_t process_start_time(pid_t pid) {
  std::ifstream in(fmt::format("/proc/{}/stat", pid));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t close = text.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  for (int i = 3; i <= 22 && rest >> field; ++i) {
    if (i == 22) return std::stoull(field);
  }
  return 0;
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return fmt::format("exit status {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    return fmt::format("killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  }
  return fmt::format("wait status {}", status);
}

}  // namespace

LocalExecutor::LocalExecutor(int slots) : slots_(slots < 1 ? 1 : slots) {}

LocalExecutor::~LocalExecutor() { cancel_all(); }

std::string LocalExecutor::dry_run(std::span<const TrainingJob> jobs) const {
  std::string out = fmt::format("# {} training(s) on this machine, {} at a time:\n", jobs.size(), slots_);
  for (const TrainingJob& j : jobs) out += fmt::format("{} >{} 2>&1\n", fmt::join(j.argv, " "), j.log_path);
  return out;
}

std::vector<std::string> LocalExecutor::submit(std::span<const TrainingJob> jobs) {
  std::vector<std::string> handles;
  for (const TrainingJob& j : jobs) {
    queue_.push_back(j);
    handles.emplace_back();  // filled when it starts; a local job cannot be reattached anyway
  }
  return handles;
}

bool LocalExecutor::reattach(const TrainingJob&, const std::string& handle) {
  // A child of an earlier loop got SIGKILL when that loop died; if one is
  // somehow alive (same pid and start time), stop it so it cannot write
  // into the run while its individual is trained again.
  unsigned long long start = 0;
  int pid = 0;
  if (std::sscanf(handle.c_str(), "local:%d:%llu", &pid, &start) == 2 && pid > 0 &&
      process_start_time(pid) == start) {
    killpg(pid, SIGKILL);
  }
  return false;
}

std::optional<JobEnd> LocalExecutor::start(const TrainingJob& job) {
  std::vector<char*> argv;
  for (const std::string& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int log = ::open(job.log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log < 0) {
    return job_end(job, EndKind::NotStarted, 0,
                  fmt::format("cannot open the training log {}: {}", job.log_path, strerror(errno)), 0);
  }
  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0) {
    ::close(log);
    return job_end(job, EndKind::NotStarted, 0, fmt::format("pipe: {}", strerror(errno)), 0);
  }
  pid_t parent = getpid();
  pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, 0);
    dup2(log, 1);
    dup2(log, 2);
    execvp(argv[0], argv.data());
    int e = errno;
    ssize_t ignored = write(report[1], &e, sizeof e);
    (void)ignored;
    _exit(127);
  }
  ::close(log);
  ::close(report[1]);
  if (pid < 0) {
    ::close(report[0]);
    return job_end(job, EndKind::NotStarted, 0, fmt::format("fork: {}", strerror(errno)), 0);
  }
  setpgid(pid, pid);
  int child_errno = 0;
  ssize_t n = read(report[0], &child_errno, sizeof child_errno);
  ::close(report[0]);
  if (n == sizeof child_errno) {
    waitpid(pid, nullptr, 0);
    return job_end(job, EndKind::NotStarted, 0,
                  fmt::format("cannot run `{}`: {}", job.argv[0], strerror(child_errno)), 0);
  }
  running_[pid] = Running{job, pid, std::chrono::steady_clock::now(), false};
  return std::nullopt;
}

void LocalExecutor::start_queued(std::vector<JobEnd>& ended) {
  while (!queue_.empty() && running_.size() < static_cast<std::size_t>(slots_)) {
    TrainingJob job = std::move(queue_.front());
    queue_.pop_front();
    if (auto failed = start(job)) ended.push_back(std::move(*failed));
  }
}

void LocalExecutor::enforce_timeouts() {
  auto now = std::chrono::steady_clock::now();
  for (auto& [pid, r] : running_) {
    double elapsed = std::chrono::duration<double>(now - r.started).count();
    if (!r.timed_out && r.job.timeout_seconds > 0 && elapsed > r.job.timeout_seconds) {
      r.timed_out = true;
      killpg(pid, SIGKILL);
    }
  }
}

void LocalExecutor::reap(std::vector<JobEnd>& ended) {
  for (auto it = running_.begin(); it != running_.end();) {
    int status = 0;
    pid_t r = waitpid(it->first, &status, WNOHANG);
    if (r != it->first) {
      ++it;
      continue;
    }
    killpg(it->first, SIGKILL);  // anything the trainer left behind
    double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.started).count();
    JobEnd end = job_end(it->second.job, EndKind::Exited, 0, describe_status(status), wall);
    if (it->second.timed_out) {
      end.kind = EndKind::TimedOut;
      end.message = fmt::format("killed after the timeout of {} s", it->second.job.timeout_seconds);
    } else if (WIFEXITED(status)) {
      end.exit_code = WEXITSTATUS(status);
    } else {
      end.kind = EndKind::Signalled;
      end.exit_code = WIFSIGNALED(status) ? WTERMSIG(status) : -1;
    }
    ended.push_back(std::move(end));
    it = running_.erase(it);
  }
}

std::vector<JobEnd> LocalExecutor::poll(std::chrono::milliseconds wait) {
  std::vector<JobEnd> ended;
  auto deadline = std::chrono::steady_clock::now() + wait;
  for (;;) {
    start_queued(ended);
    enforce_timeouts();
    reap(ended);
    start_queued(ended);
    if (!ended.empty() || active() == 0 || std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return ended;
}

void LocalExecutor::cancel_all() {
  queue_.clear();
  for (auto& [pid, r] : running_) {
    killpg(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  running_.clear();
}

}  // namespace rv::evo
