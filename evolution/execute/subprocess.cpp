#include "evolution/execute/subprocess.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace rv::evo {

namespace {

[[noreturn]] void exec_child(const std::vector<std::string>& argv, int out, int err, int report) {
  int null = ::open("/dev/null", O_RDONLY);
  if (null >= 0) dup2(null, 0);
  dup2(out, 1);
  dup2(err, 2);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  execvp(args[0], args.data());
  int e = errno;
  ssize_t ignored = write(report, &e, sizeof e);
  (void)ignored;
  _exit(127);
}

// Reads both pipes until they close or the deadline passes; false on timeout.
bool drain(int out_fd, int err_fd, CommandResult& r, std::chrono::steady_clock::time_point deadline) {
  pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open = 2;
  char buf[4096];
  while (open > 0) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    int n = ::poll(fds, 2, static_cast<int>(left.count()));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      ssize_t got = ::read(fds[i].fd, buf, sizeof buf);
      if (got > 0) {
        sinks[i]->append(buf, static_cast<std::size_t>(got));
      } else if (got == 0 || errno != EINTR) {
        fds[i].fd = -1;
        --open;
      }
    }
  }
  return true;
}

}  // namespace

std::string CommandResult::describe() const {
  if (!started) return error;
  if (timed_out) return "did not answer in time (killed)";
  std::string first = err.substr(0, err.find('\n'));
  if (first.empty()) first = out.substr(0, out.find('\n'));
  std::string how = exit_code >= 0 ? fmt::format("exit status {}", exit_code) : std::string("killed by a signal");
  return first.empty() ? how : how + ": " + first;
}

CommandResult run_command(const std::vector<std::string>& argv, double timeout_seconds) {
  CommandResult r;
  int out[2] = {-1, -1}, err[2] = {-1, -1}, report[2] = {-1, -1};
  if (argv.empty() || pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0 || pipe2(report, O_CLOEXEC) != 0) {
    for (int fd : {out[0], out[1], err[0], err[1], report[0], report[1]}) {
      if (fd >= 0) ::close(fd);
    }
    r.error = argv.empty() ? "no command" : fmt::format("cannot create a pipe: {}", strerror(errno));
    return r;
  }
  pid_t pid = fork();
  if (pid == 0) exec_child(argv, out[1], err[1], report[1]);
  for (int fd : {out[1], err[1], report[1]}) ::close(fd);
  if (pid < 0) {
    for (int fd : {out[0], err[0], report[0]}) ::close(fd);
    r.error = fmt::format("fork: {}", strerror(errno));
    return r;
  }
  int child_errno = 0;
  bool exec_failed = ::read(report[0], &child_errno, sizeof child_errno) == sizeof child_errno;
  ::close(report[0]);
  auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                          std::chrono::duration<double>(timeout_seconds));
  bool finished = exec_failed || drain(out[0], err[0], r, deadline);
  ::close(out[0]);
  ::close(err[0]);
  if (!finished) kill(pid, SIGKILL);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (exec_failed) {
    r.error = child_errno == ENOENT ? fmt::format("`{}` was not found on PATH", argv[0])
                                    : fmt::format("cannot run `{}`: {}", argv[0], strerror(child_errno));
    return r;
  }
  r.started = true;
  r.timed_out = !finished;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  return r;
}

}  // namespace rv::evo
