#include "evolution/execute/slurm_state.h"

#include <fmt/format.h>

#include <charconv>
#include <map>
#include <set>

namespace rv::evo {

namespace {

std::vector<std::string_view> split(std::string_view text, char sep) {
  std::vector<std::string_view> out;
  std::size_t from = 0;
  for (std::size_t at = text.find(sep); at != std::string_view::npos; at = text.find(sep, from)) {
    out.push_back(text.substr(from, at - from));
    from = at + 1;
  }
  out.push_back(text.substr(from));
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

template <class Int>
std::optional<Int> to_int(std::string_view s) {
  s = trim(s);
  Int v{};
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

// "KEY=VALUE KEY=VALUE ..." of one `scontrol -o` line. A value may contain
// spaces (Comment, Command with arguments): a word without '=' belongs to
// the value before it.
std::map<std::string, std::string, std::less<>> scontrol_fields(std::string_view line) {
  std::map<std::string, std::string, std::less<>> fields;
  std::string* last = nullptr;
  for (std::string_view word : split(line, ' ')) {
    if (word.empty()) continue;
    std::size_t eq = word.find('=');
    if (eq == std::string_view::npos || eq == 0) {
      if (last) *last += " " + std::string(word);
      continue;
    }
    last = &fields[std::string(word.substr(0, eq))];
    *last = std::string(word.substr(eq + 1));
  }
  return fields;
}

const std::set<std::string, std::less<>>& lost_states() {
  static const std::set<std::string, std::less<>> s{"NODE_FAIL", "BOOT_FAIL", "PREEMPTED", "REVOKED"};
  return s;
}

std::string on_node(const SlurmTaskState& s) { return s.node.empty() ? "" : " on " + s.node; }

}  // namespace

void split_wait_status(int status, int& exit_code, int& signal) {
  exit_code = (status >> 8) & 0xff;
  signal = status & 0x7f;
}

std::vector<int> expand_task_ids(std::string_view spec) {
  std::vector<int> ids;
  spec = spec.substr(0, spec.find('%'));
  for (std::string_view part : split(spec, ',')) {
    std::size_t dash = part.find('-');
    std::optional<int> lo = to_int<int>(part.substr(0, dash));
    std::optional<int> hi = dash == std::string_view::npos ? lo : to_int<int>(part.substr(dash + 1));
    if (!lo || !hi || *lo < 0 || *hi < *lo || *hi - *lo > 1000000) return {};
    for (int i = *lo; i <= *hi; ++i) ids.push_back(i);
  }
  return ids;
}

std::vector<SlurmTaskState> parse_squeue(std::string_view text) {
  std::vector<SlurmTaskState> out;
  for (std::string_view line : split(text, '\n')) {
    std::vector<std::string_view> f = split(line, '|');
    if (f.size() < 7) continue;
    std::optional<int64_t> job = to_int<int64_t>(f[1]);
    std::optional<int> task = to_int<int>(f[2]);
    std::optional<int> status = to_int<int>(f[5]);
    if (!job || !task || !status) continue;
    SlurmTaskState s{*job, *task, std::string(trim(f[3])), std::string(trim(f[4])), 0, 0,
                     std::string(trim(f[6]))};
    split_wait_status(*status, s.exit_code, s.signal);
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<SlurmTaskState> parse_scontrol(std::string_view text) {
  std::vector<SlurmTaskState> out;
  for (std::string_view line : split(text, '\n')) {
    auto f = scontrol_fields(line);
    auto get = [&](std::string_view key) {
      auto it = f.find(key);
      return it == f.end() ? std::string() : it->second;
    };
    std::optional<int64_t> job = to_int<int64_t>(get("ArrayJobId"));
    std::vector<int> tasks = expand_task_ids(get("ArrayTaskId"));
    if (!job || tasks.empty()) continue;
    SlurmTaskState s{*job, 0, get("JobState"), get("Reason"), 0, 0, get("NodeList")};
    std::string exit = get("ExitCode");  // CODE:SIGNAL
    std::size_t colon = exit.find(':');
    s.exit_code = to_int<int>(std::string_view(exit).substr(0, colon)).value_or(0);
    if (colon != std::string::npos) s.signal = to_int<int>(std::string_view(exit).substr(colon + 1)).value_or(0);
    if (s.node == "(null)") s.node.clear();
    for (int t : tasks) {
      s.task = t;
      out.push_back(s);
    }
  }
  return out;
}

TaskVerdict judge(const std::optional<SlurmTaskState>& state, std::optional<int> exit_file, bool started) {
  if (!state) {
    if (exit_file) {
      return {TaskPhase::Ended, EndKind::Exited, *exit_file,
              fmt::format("exit status {} (the task's record has left the Slurm queue)", *exit_file)};
    }
    return {TaskPhase::Lost, EndKind::Lost, 0,
            "vanished from the Slurm queue without an exit status (cancelled while pending, or purged)"};
  }
  const SlurmTaskState& s = *state;
  const std::string& st = s.state;
  if (st == "COMPLETED" || st == "FAILED" || st == "SPECIAL_EXIT") {
    if (!started && s.reason == "JobLaunchFailure") {
      return {TaskPhase::Ended, EndKind::NotStarted, s.exit_code,
              fmt::format("could not be launched{} (Slurm: JobLaunchFailure): its output file and directory, in "
                          "the run directory, are not there; the run directory must be on a filesystem every node "
                          "shares, at the same path", on_node(s))};
    }
    if (s.signal != 0) {
      return {TaskPhase::Ended, EndKind::Signalled, s.signal,
              fmt::format("was killed by signal {}{} (Slurm: {}, {})", s.signal, on_node(s), st, s.reason)};
    }
    if (s.exit_code == kCannotWriteStatus) {
      return {TaskPhase::Ended, EndKind::NotStarted, s.exit_code,
              fmt::format("could not write its training directory{}: the run directory must be on a filesystem "
                          "every node shares, at the same path", on_node(s))};
    }
    return {TaskPhase::Ended, EndKind::Exited, s.exit_code,
            fmt::format("exit status {}{} (Slurm: {})", s.exit_code, on_node(s), st)};
  }
  if (st == "TIMEOUT" || st == "DEADLINE") {
    return {TaskPhase::Ended, EndKind::TimedOut, s.signal,
            fmt::format("ran past its Slurm time limit{} (Slurm: {}; raise executor.time_limit)", on_node(s), st)};
  }
  if (st == "CANCELLED") {
    return {TaskPhase::Ended, EndKind::Signalled, s.signal ? s.signal : 15,
            fmt::format("was cancelled{} (scancel, or an administrator)", on_node(s))};
  }
  if (st == "OUT_OF_MEMORY") {
    return {TaskPhase::Ended, EndKind::Signalled, 9,
            fmt::format("ran out of memory{} (raise executor.memory_per_task)", on_node(s))};
  }
  if (lost_states().contains(st)) {
    return {TaskPhase::Lost, EndKind::Lost, 0, fmt::format("was lost by the cluster{} (Slurm: {}, {})", on_node(s), st, s.reason)};
  }
  return {TaskPhase::Active, EndKind::Exited, 0, st};  // PENDING, RUNNING, COMPLETING, REQUEUED, SUSPENDED, ...
}

}  // namespace rv::evo
